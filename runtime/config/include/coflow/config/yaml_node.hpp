#pragma once
// Typed, validated access to a YAML configuration file. Every failure throws
// ConfigError whose message is one line: "<file>: <dotted.key>: <what is wrong>".
// Components read their own sections with this API (in their node/ folders), so
// that one file can carry the scenario and every component's tuning.

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace coflow::config {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

// A view of one YAML mapping (or list element) plus where it came from.
class Node {
 public:
  // Reads and parses a file; throws ConfigError (key "-") when unreadable or not YAML.
  static Node load_file(const std::string& path);
  // Parses text (tests, embedded defaults); `origin` stands in for the file name.
  static Node load_string(const std::string& text, const std::string& origin);

  bool has(const std::string& key) const;
  // Required / optional sub-mapping. An absent optional one reads as an empty mapping,
  // so every key in it takes its default.
  Node child(const std::string& key) const;
  Node optional_child(const std::string& key) const;
  // Elements of a list (an absent optional list is empty).
  std::vector<Node> list(const std::string& key, bool required) const;

  // Scalars. `required_*` throws when missing; `optional_*` returns `fallback` when
  // missing. Both throw on a wrong type, a non-finite number or a value outside
  // [min, max].
  double required_double(const std::string& key, double min = -1e300, double max = 1e300) const;
  double optional_double(const std::string& key, double fallback, double min = -1e300,
                         double max = 1e300) const;
  int required_int(const std::string& key, int min = -2147483647, int max = 2147483647) const;
  int optional_int(const std::string& key, int fallback, int min = -2147483647,
                   int max = 2147483647) const;
  bool optional_bool(const std::string& key, bool fallback) const;
  std::string required_string(const std::string& key) const;
  std::string optional_string(const std::string& key, const std::string& fallback) const;
  // Fixed-size numeric lists, such as `start: [0.0, 0.0]`.
  Eigen::Vector2d required_vec2(const std::string& key) const;
  Eigen::Vector3d optional_vec3(const std::string& key, const Eigen::Vector3d& fallback) const;
  std::vector<double> optional_doubles(const std::string& key, const std::vector<double>& fallback,
                                       double min = -1e300, double max = 1e300) const;

  // A list of plain strings, such as `processes: [planner, agent 1]`.
  std::vector<std::string> optional_strings(const std::string& key,
                                            const std::vector<std::string>& fallback) const;

  // Throws a ConfigError for `key` under this node (for checks that span keys).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // Rejects keys not in `known`: a misspelt key must not silently take a default.
  void reject_unknown(const std::vector<std::string>& known) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const;

 private:
  Node(std::shared_ptr<const YAML::Node> node, std::string file, std::string path);
  std::shared_ptr<const YAML::Node> node_;
  std::string file_;
  std::string path_;  // dotted path of this node, "" at the root
};

}  // namespace coflow::config
