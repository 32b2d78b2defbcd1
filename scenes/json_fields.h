// json_fields.h — the scene file's JSON, read with the path of every value,
// so that each check can name the file and the field it rejects
// ("objects[1].transform.rotate.axis"); internal to scenes/.
// Inputs: the scene text (parseJson: the bounded DOM) and a file name; then
// a Field per value, whose checks (type, range, array length, the keys an
// object allows) throw InputError{file, path, message}.
// Does not: read files, or know what any key of a scene means (the
// parse_*.cpp files and scene_file.cpp do).
#pragma once

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <nlohmann/json.hpp>

#include "scenes/scene.h"

namespace tessera::scenes::detail {

using nlohmann::json;

// "an integer", "a string", ...: the type a check got, for its message.
const char* typeName(const json& j);

// v as an ostream writes it (6 significant digits), for messages.
std::string formatNumber(double v);

// A JSON value and where it is.
class Field {
 public:
  Field(const std::string& file, const json& value, std::string path)
      : file_(&file), value_(&value), path_(std::move(path)) {}

  const json& value() const { return *value_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(*file_, path_, message); }

  std::string childPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // The member `key`, or nothing when absent.
  std::optional<Field> find(const std::string& key) const {
    auto it = value_->find(key);
    if (it == value_->end()) return std::nullopt;
    return Field(*file_, *it, childPath(key));
  }
  Field require(const std::string& key) const {
    auto f = find(key);
    if (!f) throw InputError(*file_, childPath(key), "missing required key");
    return *f;
  }
  Field at(std::size_t i) const {
    return Field(*file_, (*value_)[i], path_ + "[" + std::to_string(i) + "]");
  }

  // An object whose keys are all in `allowed`.
  void expectObject(std::initializer_list<const char*> allowed) const {
    if (!value_->is_object()) fail(std::string("expected an object, got ") + typeName(*value_));
    for (auto it = value_->begin(); it != value_->end(); ++it) {
      bool known = false;
      for (const char* k : allowed) known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
        throw InputError(*file_, childPath(it.key()), "unknown key '" + it.key() + "' (allowed here: " + list + ")");
      }
    }
  }
  void expectArray() const {
    if (!value_->is_array()) fail(std::string("expected an array, got ") + typeName(*value_));
  }

  double number() const {
    if (!value_->is_number()) fail(std::string("expected a number, got ") + typeName(*value_));
    const double v = value_->get<double>();
    // JSON has no NaN or Infinity literals; an overflowing literal (1e999) is how one gets here.
    if (!std::isfinite(v)) fail("number is not finite");
    return v;
  }
  float numberFloat() const {
    const double v = number();
    if (!std::isfinite(float(v))) fail("number " + formatNumber(v) + " overflows a float");
    return float(v);
  }
  float numberAtLeast(double lo) const {
    const float v = numberFloat();
    if (!(v >= lo)) fail("must be >= " + formatNumber(lo) + ", got " + formatNumber(v));
    return v;
  }
  float numberAbove(double lo) const {
    const float v = numberFloat();
    if (!(v > lo)) fail("must be > " + formatNumber(lo) + ", got " + formatNumber(v));
    return v;
  }
  int integer(int lo, int hi) const {
    if (!value_->is_number_integer()) fail(std::string("expected an integer, got ") + typeName(*value_));
    // Through double: every int is exact, and a huge unsigned value still compares as out of range.
    const double v = value_->get<double>();
    if (v < lo || v > hi) {
      fail("must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + value_->dump());
    }
    return int(v);
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail(std::string("expected true or false, got ") + typeName(*value_));
    return value_->get<bool>();
  }
  std::string string() const {
    if (!value_->is_string()) fail(std::string("expected a string, got ") + typeName(*value_));
    return value_->get<std::string>();
  }
  template <class E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    std::string list;
    for (const auto& [name, e] : options) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    if (!value_->is_string()) fail("expected one of " + list + ", got " + typeName(*value_));
    const std::string s = value_->get<std::string>();
    for (const auto& [name, e] : options) {
      if (s == name) return e;
    }
    fail("unknown value \"" + s + "\" (expected one of " + list + ")");
  }
  // An array of exactly n finite numbers.
  std::vector<float> numbers(std::size_t n) const { return numbers(n, n); }
  std::vector<float> numbers(std::size_t minCount, std::size_t maxCount) const {
    expectArray();
    const std::size_t size = value_->size();
    if (size < minCount || size > maxCount) {
      fail("expected " + std::to_string(minCount) + (minCount == maxCount ? "" : " or " + std::to_string(maxCount)) +
           " numbers, got " + std::to_string(size));
    }
    std::vector<float> out;
    for (std::size_t i = 0; i < size; ++i) out.push_back(at(i).numberFloat());
    return out;
  }
  glm::vec3 vec3() const {
    const auto v = numbers(3);
    return {v[0], v[1], v[2]};
  }
  glm::vec3 nonZeroVec3() const {
    const glm::vec3 v = vec3();
    if (v == glm::vec3(0.0f)) fail("must not be the zero vector (it gives a direction)");
    return v;
  }
  // [r, g, b] (alpha 1) or [r, g, b, a]; components >= 0 (no upper bound:
  // light intensities above 1 are meaningful), alpha in [0, 1].
  glm::vec4 colour() const {
    const auto v = numbers(3, 4);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0.0f) at(i).fail("colour component must be >= 0");
    }
    if (v.size() == 4 && v[3] > 1.0f) at(3).fail("alpha must be in [0, 1]");
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
  }

 private:
  const std::string* file_;
  const json* value_;
  std::string path_;
};

// The DOM of a scene text, built with the bounds of scene_file.h
// (kMaxSceneFileBytes, kMaxJsonMembers, kMaxJsonValues, kMaxJsonDepth);
// duplicate keys, a number beyond double range and syntax errors are
// refused, each an InputError naming `fileName` and the field (syntax
// errors: field empty, message with line and column).
json parseJson(std::string_view text, const std::string& fileName);

}  // namespace tessera::scenes::detail
