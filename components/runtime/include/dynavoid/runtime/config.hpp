// Parameter loading for every component: one struct with defaults, a YAML file
// that may override any of its keys, and errors that name file and key.
//
// Usage (in a component's params.cpp):
//
//   void read(ParamReader& r, TrackerParams& p) {
//     r.get("d_m", p.d_m);
//     r.get("n_c", p.n_c);
//   }
//
// ParamReader::get leaves the default in place when the key is absent, throws
// ConfigError("file:path.key: reason") on a wrong type, and finish() throws on
// any key that was never asked for (unknown keys are an error, DESIGN.md 6).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace dynavoid::runtime {

/// A configuration problem. what() is "file:key: reason", one line.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& reason);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_, reason_;
};

/// Reads typed values out of one YAML mapping and remembers which keys were read.
class ParamReader {
 public:
  /// `node` must be a mapping (or null, which reads as empty). `path` is the dotted
  /// prefix of this mapping inside the file ("" at the top).
  ParamReader(YAML::Node node, std::string file, std::string path = "");

  /// Loads a YAML file. Throws ConfigError(file, "", reason) when it cannot be read.
  static ParamReader from_file(const std::string& file);
  /// Parses YAML text (tests, --set overrides). `origin` names it in errors.
  static ParamReader from_string(const std::string& text, const std::string& origin);

  bool has(const std::string& key) const;

  /// Reads key into value when present; keeps value (the default) otherwise.
  template <class T>
  void get(const std::string& key, T& value);

  /// Reads a key that must be present.
  template <class T>
  void require(const std::string& key, T& value) {
    if (!has(key)) fail(key, "required key is missing");
    get(key, value);
  }

  /// A nested mapping. Missing keys give an empty reader (all defaults).
  ParamReader child(const std::string& key);
  /// A nested sequence of mappings.
  std::vector<ParamReader> children(const std::string& key);

  /// Throws ConfigError naming the first key that nobody read. Call after reading.
  void finish() const;

  /// Throws ConfigError for key with reason.
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  const std::string& file() const { return file_; }
  std::string key_path(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

/// Validation result: nullopt when valid, else {key, reason}.
struct Invalid {
  std::string key;
  std::string reason;
};
using Validation = std::optional<Invalid>;

/// Throws ConfigError(file, key, reason) if v holds a problem.
void throw_if_invalid(const Validation& v, const std::string& file);

/// Helpers for validate() functions: return the first problem.
inline Validation require_positive(const char* key, double v) {
  if (!(v > 0)) return Invalid{key, "must be > 0 (got " + std::to_string(v) + ")"};
  return std::nullopt;
}
inline Validation require_non_negative(const char* key, double v) {
  if (!(v >= 0)) return Invalid{key, "must be >= 0 (got " + std::to_string(v) + ")"};
  return std::nullopt;
}
inline Validation require_range(const char* key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    return Invalid{key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                            "] (got " + std::to_string(v) + ")"};
  return std::nullopt;
}
/// Returns the first non-empty validation of the list.
inline Validation first_invalid(std::initializer_list<Validation> checks) {
  for (const auto& c : checks)
    if (c) return c;
  return std::nullopt;
}

/// Applies "a.b.c=value" overrides (dynavoid-run --set) onto a YAML tree. The value
/// is parsed as YAML (so numbers, booleans and [lists] work).
void apply_override(YAML::Node& root, const std::string& assignment);

// Supported get<T> types.
extern template void ParamReader::get<bool>(const std::string&, bool&);
extern template void ParamReader::get<int>(const std::string&, int&);
extern template void ParamReader::get<std::uint32_t>(const std::string&, std::uint32_t&);
extern template void ParamReader::get<std::uint64_t>(const std::string&, std::uint64_t&);
extern template void ParamReader::get<double>(const std::string&, double&);
extern template void ParamReader::get<float>(const std::string&, float&);
extern template void ParamReader::get<std::string>(const std::string&, std::string&);
extern template void ParamReader::get<std::vector<double>>(const std::string&, std::vector<double>&);
extern template void ParamReader::get<std::vector<std::string>>(const std::string&,
                                                                std::vector<std::string>&);
extern template void ParamReader::get<std::array<double, 3>>(const std::string&,
                                                             std::array<double, 3>&);
extern template void ParamReader::get<std::vector<std::array<double, 3>>>(
    const std::string&, std::vector<std::array<double, 3>>&);

}  // namespace dynavoid::runtime
