#include "dynavoid/runtime/config.hpp"

#include <cmath>
#include <sstream>
#include <type_traits>

namespace dynavoid::runtime {

namespace {
std::string join_reason(const std::string& file, const std::string& key,
                        const std::string& reason) {
  std::string s = file;
  if (!key.empty()) s += ":" + key;
  return s + ": " + reason;
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "scalar '" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "undefined";
  }
}

template <class T>
T scalar_as(const ParamReader& r, const std::string& key, const YAML::Node& n, const char* what) {
  if (!n.IsScalar()) r.fail(key, std::string("expected ") + what + ", got " + kind_of(n));
  try {
    if constexpr (std::is_same_v<T, bool>) {
      return n.as<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      // yaml-cpp happily turns "1.5" into 1 for some types; be strict.
      const std::string& s = n.Scalar();
      if (s.find_first_of(".eE") != std::string::npos && s.rfind("0x", 0) != 0)
        throw YAML::BadConversion(n.Mark());
      if constexpr (std::is_unsigned_v<T>) {
        if (!s.empty() && s[0] == '-') throw YAML::BadConversion(n.Mark());
      }
      return n.as<T>();
    } else {
      return n.as<T>();
    }
  } catch (const YAML::Exception&) {
    r.fail(key, std::string("expected ") + what + ", got " + kind_of(n));
  }
}

template <class T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_same_v<T, int>) return "an integer";
  else if constexpr (std::is_unsigned_v<T>) return "a non-negative integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}
}  // namespace

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& reason)
    : std::runtime_error(join_reason(file, key, reason)), file_(file), key_(key), reason_(reason) {}

ParamReader::ParamReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap())
    throw ConfigError(file_, path_, "expected a mapping, got " + kind_of(node_));
}

ParamReader ParamReader::from_file(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file, "", "cannot open file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, "", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return ParamReader(root, file);
}

ParamReader ParamReader::from_string(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin, "", "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return ParamReader(root, origin);
}

bool ParamReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key].IsDefined();
}

std::string ParamReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void ParamReader::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(file_, key_path(key), reason);
}

template <class T>
void ParamReader::get(const std::string& key, T& value) {
  read_.insert(key);
  if (!has(key)) return;
  const YAML::Node n = node_[key];
  if constexpr (std::is_same_v<T, std::vector<double>> ||
                std::is_same_v<T, std::vector<std::string>>) {
    using E = typename T::value_type;
    if (!n.IsSequence()) fail(key, "expected a list, got " + kind_of(n));
    T out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(scalar_as<E>(*this, key + "[" + std::to_string(i) + "]", n[i], type_name<E>()));
    value = std::move(out);
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    if (!n.IsSequence() || n.size() != 3)
      fail(key, "expected a list of 3 numbers, got " + kind_of(n));
    for (std::size_t i = 0; i < 3; ++i)
      value[i] = scalar_as<double>(*this, key + "[" + std::to_string(i) + "]", n[i], "a number");
  } else if constexpr (std::is_same_v<T, std::vector<std::array<double, 3>>>) {
    if (!n.IsSequence()) fail(key, "expected a list of [x, y, z], got " + kind_of(n));
    T out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      if (!n[i].IsSequence() || n[i].size() != 3)
        fail(k, "expected a list of 3 numbers, got " + kind_of(n[i]));
      std::array<double, 3> a{};
      for (std::size_t j = 0; j < 3; ++j)
        a[j] = scalar_as<double>(*this, k + "[" + std::to_string(j) + "]", n[i][j], "a number");
      out.push_back(a);
    }
    value = std::move(out);
  } else {
    value = scalar_as<T>(*this, key, n, type_name<T>());
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(key, "must be a finite number");
    }
  }
}

ParamReader ParamReader::child(const std::string& key) {
  read_.insert(key);
  if (!has(key)) return ParamReader(YAML::Node(), file_, key_path(key));
  return ParamReader(node_[key], file_, key_path(key));
}

std::vector<ParamReader> ParamReader::children(const std::string& key) {
  read_.insert(key);
  std::vector<ParamReader> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list, got " + kind_of(n));
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], file_, key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

void ParamReader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!read_.count(k)) fail(k, "unknown key");
  }
}

void throw_if_invalid(const Validation& v, const std::string& file) {
  if (v) throw ConfigError(file, v->key, v->reason);
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", assignment, "expected key=value");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set", path, "value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  // yaml-cpp nodes are handles, and Node::operator= writes through the handle, so
  // each level is a freshly constructed node (copy construction rebinds).
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node parent = chain.back();
    if (!parent[parts[i]].IsDefined() || parent[parts[i]].IsNull())
      parent[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next(parent[parts[i]]);
    if (!next.IsMap()) throw ConfigError("--set", path, "'" + parts[i] + "' is not a mapping");
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

template void ParamReader::get<bool>(const std::string&, bool&);
template void ParamReader::get<int>(const std::string&, int&);
template void ParamReader::get<std::uint32_t>(const std::string&, std::uint32_t&);
template void ParamReader::get<std::uint64_t>(const std::string&, std::uint64_t&);
template void ParamReader::get<double>(const std::string&, double&);
template void ParamReader::get<float>(const std::string&, float&);
template void ParamReader::get<std::string>(const std::string&, std::string&);
template void ParamReader::get<std::vector<double>>(const std::string&, std::vector<double>&);
template void ParamReader::get<std::vector<std::string>>(const std::string&,
                                                         std::vector<std::string>&);
template void ParamReader::get<std::array<double, 3>>(const std::string&, std::array<double, 3>&);
template void ParamReader::get<std::vector<std::array<double, 3>>>(
    const std::string&, std::vector<std::array<double, 3>>&);

}  // namespace dynavoid::runtime
