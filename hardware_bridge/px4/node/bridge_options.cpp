#include "bridge_options.hpp"

#include <cstring>

namespace coflow::px4::node {

bool take_bridge_options(int argc, char** argv, BridgeOptions& out, std::vector<char*>& rest,
                         std::string& error) {
  rest.clear();
  if (argc > 0) rest.push_back(argv[0]);
  bool release_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string key = arg;
    std::string value;
    bool has_value = false;
    if (const auto eq = arg.find('='); eq != std::string::npos && arg.rfind("--", 0) == 0) {
      key = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      has_value = true;
    }
    if (key != "--namespace" && key != "--px4-release" && key != "--mode") {
      rest.push_back(argv[i]);
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) {
        error = key + ": needs a value";
        return false;
      }
      value = argv[++i];
    }
    if (key == "--namespace") {
      if (!value.empty() && !valid_namespace(value)) {
        error = "--namespace " + value +
                ": not a PX4 namespace (a letter, then letters, digits or _, at most 64)";
        return false;
      }
      out.ns = value;
    } else if (key == "--px4-release") {
      const auto r = parse_release(value);
      if (!r) {
        error = "--px4-release " + value + ": unknown release (1.14, 1.15, 1.16)";
        return false;
      }
      out.release = *r;
      release_given = true;
    } else {
      if (value == "actuator_motors") value = "direct_actuator";
      const auto m = parse_control_mode(value);
      if (!m) {
        error = "--mode " + value + ": unknown mode (actuator_motors, thrust_torque)";
        return false;
      }
      out.mode = *m;
    }
  }
  for (const char* a : rest) {
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0 ||
        std::strcmp(a, "--version") == 0)
      return true;  // the parser prints it (coflow launch asks every binary for --version)
  }
  if (!release_given) {
    error = "--px4-release: required (1.14, 1.15 or 1.16: the firmware's release)";
    return false;
  }
  if (const char* why = control_mode_problem(out.release, out.mode)) {
    error = std::string("--mode ") + std::string(to_string(out.mode)) + ": " + why;
    return false;
  }
  return true;
}

}  // namespace coflow::px4::node
