#include "schemas.hpp"

#include <regex>
#include <set>
#include <sstream>

namespace coflow::record {

namespace {

// Appends `name` to `out` after its includes; each file once.
void flatten_into(const IdlFiles& files, const std::string& name, std::set<std::string>& done,
                  std::string& out) {
  if (!done.insert(name).second) return;
  const auto it = files.find(name);
  if (it == files.end()) return;
  static const std::regex kInclude(R"(^\s*#include\s+["<]([^">]+)[">])");
  std::istringstream in(it->second);
  std::string own;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, kInclude)) {
      flatten_into(files, m[1].str(), done, out);
    } else {
      own += line + "\n";
    }
  }
  out += "// " + name + "\n" + own;
}

}  // namespace

std::string flattened_idl(const IdlFiles& files, const std::string& type_name) {
  const auto colon = type_name.rfind("::");
  const std::string short_name =
      colon == std::string::npos ? type_name : type_name.substr(colon + 2);
  const std::regex defines("\\bstruct\\s+" + short_name + "\\s*\\{");
  for (const auto& [name, text] : files) {
    if (!std::regex_search(text, defines)) continue;
    std::set<std::string> done;
    std::string out;
    flatten_into(files, name, done, out);
    return out;
  }
  return {};
}

}  // namespace coflow::record
