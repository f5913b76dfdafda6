#pragma once
// Strict YAML reading for scenario and dataset files (Drake-style): every value is read through a
// YamlValue that knows its file, its key path and its line, so every error message names all three
// and what was expected. A map is closed with expect_no_other_keys(): an unknown key is an error.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/infra/errors.hpp"

namespace sm7::app {

// The error of expect_no_other_keys: `key` ("cameras[0].distortion") is no key of the schema there.
// A UserError like any other; a sweep tells by it a parameter path that names no key.
struct UnknownKeyError : UserError {
  UnknownKeyError(const std::string& message, std::string unknown_key)
      : UserError(message), key(std::move(unknown_key)) {}
  std::string key;
};

// The most values a YAML file may hold once its aliases are expanded (every scalar, list and map
// counts one): far above any scenario, spec or trajectory, far below what takes a second to read.
inline constexpr long kMaxYamlValues = 200000;

class YamlValue {
 public:
  // Loads a whole file; a missing, unreadable or malformed file is a UserError.
  static YamlValue load_file(const std::string& path);
  // A tree built or edited in memory (a sweep's point), read as if it were the file `file`: the
  // same checks as load_file, messages naming `file` (an edited value has no line).
  static YamlValue from_tree(const YAML::Node& root, const std::string& file);
  // The tree itself, to copy and edit (YAML::Clone), never to read from: reads go through YamlValue.
  const YAML::Node& tree() const { return node_; }

  const std::string& file() const { return *file_; }
  const std::string& key() const { return key_; }  // "cameras[1].fovy_deg"; "" at the top

  // "FILE:LINE: KEY" (no line for an edited value; "(top level)" for the root): where a message
  // puts this value.
  std::string where() const;
  // Throws UserError "FILE:LINE: KEY: expected WHAT, got ..." (the value), or got `got` in words.
  [[noreturn]] void fail(const std::string& expected) const;
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool has(const std::string& key) const;

  // Map access. Each key read is remembered for expect_no_other_keys().
  YamlValue at(const std::string& key) const;  // a missing key is an error
  std::optional<YamlValue> find(const std::string& key) const;
  void expect_no_other_keys() const;

  // Scalars and sequences.
  double number() const;  // finite
  double number_in(double lo, double hi, bool lo_open, bool hi_open, const std::string& unit) const;
  long integer() const;
  long integer_in(long lo, long hi) const;
  std::string string() const;
  bool boolean() const;
  std::vector<YamlValue> sequence() const;
  Eigen::Vector3d vector3() const;  // [x, y, z]

  // Conveniences for optional keys.
  double number_or(const std::string& key, double fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;

 private:
  YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string key);
  std::string describe() const;  // what the value is, for "got ..."
  // Refuses duplicate and non-scalar keys in every map below node.
  static void check_keys(const YAML::Node& node, const std::shared_ptr<const std::string>& file,
                         const std::string& key);
  // The scalar as T, or fail(expected) when it is not a scalar or does not convert.
  template <typename T>
  T scalar_as(const std::string& expected) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string key_;
  std::shared_ptr<std::set<std::string>> read_keys_ = std::make_shared<std::set<std::string>>();
};

}  // namespace sm7::app
