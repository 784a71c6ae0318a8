#include <iostream>

#include "commands.hpp"

namespace coflow::tools {

int run(const RunArgs& args) {
  (void)args;
  std::cerr << "coflow run: not available yet in this build\n";
  return 1;
}

}  // namespace coflow::tools
