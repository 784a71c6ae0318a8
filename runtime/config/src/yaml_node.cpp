#include "coflow/config/yaml_node.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace coflow::config {

namespace {

// Messages are one line of sane length whatever a file holds: control characters (a
// newline or NUL in a key) are escaped, and a part longer than `max` is cut.
std::string printable(const std::string& s, std::size_t max = 160) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
    if (out.size() > max) {
      out.resize(max);
      out += "...";
      break;
    }
  }
  return out;
}

}  // namespace

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& what)
    : std::runtime_error(printable(file) + ": " + printable(key) + ": " + printable(what, 240)),
      file_(file),
      key_(key) {}

Node::Node(std::shared_ptr<const YAML::Node> node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

namespace {

// yaml-cpp folds line breaks into messages; keep the error on one line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// yaml-cpp keeps both entries of a key given twice (and node[key] finds the first): a
// second value must not be silently ignored.
void reject_duplicates(const YAML::Node& n, const std::string& origin, const std::string& path) {
  if (n.IsMap()) {
    std::vector<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw ConfigError(origin, path.empty() ? "-" : path, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      const std::string p = path.empty() ? k : path + "." + k;
      if (std::find(seen.begin(), seen.end(), k) != seen.end())
        throw ConfigError(origin, p, "is given twice");
      seen.push_back(k);
      reject_duplicates(kv.second, origin, p);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      reject_duplicates(n[i], origin, path + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

Node Node::load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "-", "cannot be read");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw ConfigError(path, "-", "cannot be read");
  return load_string(buffer.str(), path);
}

Node Node::load_string(const std::string& text, const std::string& origin) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, "-", "not valid YAML (" + one_line(e.what()) + ")");
  }
  if (docs.size() > 1) {
    throw ConfigError(origin, "-",
                      "holds " + std::to_string(docs.size()) + " YAML documents; one is expected");
  }
  const YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  if (!root.IsMap()) throw ConfigError(origin, "-", "must be a YAML mapping of keys");
  reject_duplicates(root, origin, "");
  return Node(std::make_shared<const YAML::Node>(root), origin, "");
}

std::string Node::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void Node::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_, key_path(key), what);
}

bool Node::has(const std::string& key) const {
  if (!node_->IsMap()) return false;
  const YAML::Node v = (*node_)[key];
  if (!v.IsDefined()) return false;
  // `mass: ~` or `mass:` is not "the default": say so rather than guess.
  if (v.IsNull()) fail(key, "has no value (leave the key out for its default)");
  return true;
}

Node Node::child(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  const YAML::Node v = (*node_)[key];
  if (!v.IsMap()) fail(key, "must be a mapping");
  return Node(std::make_shared<const YAML::Node>(v), file_, key_path(key));
}

Node Node::optional_child(const std::string& key) const {
  if (!has(key))
    return Node(std::make_shared<const YAML::Node>(YAML::Node(YAML::NodeType::Map)), file_,
                key_path(key));
  return child(key);
}

std::vector<Node> Node::list(const std::string& key, bool required) const {
  std::vector<Node> out;
  if (!has(key)) {
    if (required) fail(key, "is required");
    return out;
  }
  const YAML::Node v = (*node_)[key];
  if (!v.IsSequence()) fail(key, "must be a list");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!v[i].IsMap()) throw ConfigError(file_, p, "must be a mapping");
    out.push_back(Node(std::make_shared<const YAML::Node>(v[i]), file_, p));
  }
  return out;
}

namespace {

double as_double(const Node& n, const YAML::Node& v, const std::string& key) {
  if (!v.IsScalar()) n.fail(key, "must be a number");
  double d = 0.0;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    n.fail(key, "must be a number, not '" + v.Scalar() + "'");
  }
  if (!std::isfinite(d)) n.fail(key, "must be a finite number, not '" + v.Scalar() + "'");
  return d;
}

void check_range(const Node& n, const std::string& key, double v, double min, double max) {
  if (v < min || v > max) {
    std::ostringstream s;
    s << "must be in [" << min << ", " << max << "], not " << v;
    n.fail(key, s.str());
  }
}

}  // namespace

double Node::required_double(const std::string& key, double min, double max) const {
  if (!has(key)) fail(key, "is required");
  const double v = as_double(*this, (*node_)[key], key);
  check_range(*this, key, v, min, max);
  return v;
}

double Node::optional_double(const std::string& key, double fallback, double min,
                             double max) const {
  return has(key) ? required_double(key, min, max) : fallback;
}

int Node::required_int(const std::string& key, int min, int max) const {
  if (!has(key)) fail(key, "is required");
  const YAML::Node v = (*node_)[key];
  if (!v.IsScalar()) fail(key, "must be a whole number");
  long long i = 0;
  try {
    i = v.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a whole number, not '" + v.Scalar() + "'");
  }
  if (i < min || i > max) {
    fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], not " +
                  std::to_string(i));
  }
  return static_cast<int>(i);
}

int Node::optional_int(const std::string& key, int fallback, int min, int max) const {
  return has(key) ? required_int(key, min, max) : fallback;
}

bool Node::optional_bool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node v = (*node_)[key];
  try {
    if (v.IsScalar()) return v.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "must be true or false");
}

std::string Node::required_string(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  const YAML::Node v = (*node_)[key];
  if (!v.IsScalar()) fail(key, "must be a string");
  return v.Scalar();
}

std::string Node::optional_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? required_string(key) : fallback;
}

namespace {

std::vector<double> numbers(const Node& n, const YAML::Node& v, const std::string& key) {
  if (!v.IsSequence()) n.fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(as_double(n, v[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace

Eigen::Vector2d Node::required_vec2(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  const std::vector<double> v = numbers(*this, (*node_)[key], key);
  if (v.size() != 2) fail(key, "must be a list of 2 numbers [x, y]");
  return {v[0], v[1]};
}

Eigen::Vector3d Node::optional_vec3(const std::string& key, const Eigen::Vector3d& fallback) const {
  if (!has(key)) return fallback;
  const std::vector<double> v = numbers(*this, (*node_)[key], key);
  if (v.size() != 3) fail(key, "must be a list of 3 numbers");
  return {v[0], v[1], v[2]};
}

std::vector<double> Node::optional_doubles(const std::string& key,
                                           const std::vector<double>& fallback, double min,
                                           double max) const {
  if (!has(key)) return fallback;
  std::vector<double> v = numbers(*this, (*node_)[key], key);
  for (std::size_t i = 0; i < v.size(); ++i) {
    check_range(*this, key + "[" + std::to_string(i) + "]", v[i], min, max);
  }
  return v;
}

std::vector<std::string> Node::optional_strings(const std::string& key,
                                                const std::vector<std::string>& fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node v = (*node_)[key];
  if (!v.IsSequence()) fail(key, "must be a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsScalar()) fail(key + "[" + std::to_string(i) + "]", "must be a string");
    out.push_back(v[i].Scalar());
  }
  return out;
}

void Node::reject_unknown(const std::vector<std::string>& known) const {
  if (!node_->IsMap()) return;
  for (const auto& kv : *node_) {
    const std::string k = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), k) == known.end()) fail(k, "is not a known key");
  }
}

}  // namespace coflow::config
