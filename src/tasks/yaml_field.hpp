#pragma once
// A YAML node together with where it is (file, line, field path), so that every error about
// a task file says "FILE:LINE: FIELD: expected ...". Reading is strict: a map's keys are
// checked against the ones the reader knows, and scalars must convert exactly.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

#include "torq/common/error.hpp"
#include "torq/spatial/types.hpp"

namespace torq::detail {

class YamlField {
 public:
  YamlField(YAML::Node node, std::string path, const std::string* source, int fallback_line = -1)
      : node_(std::move(node)), path_(std::move(path)), source_(source) {
    line_ = fallback_line;
    if (node_.IsDefined() && node_.Mark().line >= 0) line_ = node_.Mark().line;
  }

  // Assigning a YAML::Node writes into the document it belongs to, so a field is never
  // reassigned, only copied.
  YamlField(const YamlField&) = default;
  YamlField& operator=(const YamlField&) = delete;

  const std::string& path() const { return path_; }
  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  std::size_t size() const { return node_.size(); }

  /// The child `key` of a map (possibly undefined).
  YamlField operator[](const std::string& key) const {
    const YAML::Node& node = node_;  // const access: never inserts the key
    return {node.IsMap() ? node[key] : YAML::Node(YAML::NodeType::Undefined),
            path_.empty() ? key : path_ + "." + key, source_, line_};
  }
  /// Entry i of a sequence.
  YamlField at(std::size_t i) const {
    const YAML::Node& node = node_;
    return {node[i], path_ + "[" + std::to_string(i) + "]", source_, line_};
  }
  /// The keys of a map, in file order.
  std::vector<std::string> keys() const {
    std::vector<std::string> result;
    for (auto it = node_.begin(); it != node_.end(); ++it) result.push_back(it->first.Scalar());
    return result;
  }

  /// Throws unless this is a map whose keys are all among `allowed`.
  void expect_map(std::initializer_list<const char*> allowed) const {
    if (!node_.IsMap()) fail("expected a map");
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool known = false;
      std::string list;
      for (const char* name : allowed) {
        known = known || key == name;
        list += std::string(list.empty() ? "" : ", ") + name;
      }
      if (!known) {
        const YamlField child{it->second, path_.empty() ? key : path_ + "." + key, source_, line_};
        child.fail("unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }
  void expect_sequence() const {
    if (!node_.IsSequence()) fail("expected a list");
  }

  /// Whether this scalar reads as an integer / a number.
  bool reads_as_number() const {
    double value = 0;
    return node_.IsScalar() && YAML::convert<double>::decode(node_, value);
  }

  std::string text() const {
    if (!node_.IsScalar()) fail("expected a string");
    return node_.Scalar();
  }
  double number() const {
    if (!node_.IsScalar()) fail("expected a number");
    double value = 0;
    if (!YAML::convert<double>::decode(node_, value))
      fail("expected a number, got '" + node_.Scalar() + "'");
    return value;
  }
  /// A finite number in [lower, upper].
  double number_in(double lower, double upper, const std::string& expected) const {
    const double value = number();
    if (!std::isfinite(value) || value < lower || value > upper) fail("expected " + expected);
    return value;
  }
  int integer() const {
    if (!node_.IsScalar()) fail("expected an integer");
    long long value = 0;
    if (!YAML::convert<long long>::decode(node_, value) || value < -2147483647LL ||
        value > 2147483647LL)
      fail("expected an integer, got '" + node_.Scalar() + "'");
    return static_cast<int>(value);
  }
  bool boolean() const {
    bool value = false;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value))
      fail("expected true or false");
    return value;
  }
  /// A list of finite numbers; of `expected_size` entries unless it is negative.
  VectorX<double> vector(long expected_size = -1) const {
    if (!node_.IsSequence())
      fail(expected_size < 0 ? "expected a list of numbers"
                             : "expected a list of " + std::to_string(expected_size) + " numbers");
    if (expected_size >= 0 && static_cast<long>(node_.size()) != expected_size)
      fail("expected " + std::to_string(expected_size) + " numbers, got " +
           std::to_string(node_.size()));
    VectorX<double> result(static_cast<Eigen::Index>(node_.size()));
    for (std::size_t i = 0; i < node_.size(); ++i) {
      result[static_cast<Eigen::Index>(i)] = at(i).number();
      if (!std::isfinite(result[static_cast<Eigen::Index>(i)]))
        at(i).fail("expected a finite number");
    }
    return result;
  }
  Vector3<double> vector3() const { return vector(3); }

  /// "SOURCE:LINE: FIELD: message".
  [[noreturn]] void fail(const std::string& message) const {
    std::string where = *source_;
    if (line_ >= 0) where += ":" + std::to_string(line_ + 1);
    throw InputError(where + ": " + (path_.empty() ? "" : path_ + ": ") + message);
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* source_;
  int line_ = -1;  // 0-based line of the node, or of its parent when it is missing
};

}  // namespace torq::detail
