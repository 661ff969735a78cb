#pragma once
// A thin reader over nlohmann::json that remembers the JSON path of every value it hands out, so
// every validation failure can name the field (STYLE.md §5). Include it from .cpp files only (it
// pulls in nlohmann/json). Paths are dotted ("muscles.SO.optimal_fiber_length_mm", model files)
// or JSON pointers ("/eyes/right/surgeries/0/mm", patient files).
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/frames.hpp"

namespace eyesim::detail {

enum class PathStyle { Dotted, Pointer };

inline std::string join_path(const std::string& base, const std::string& key, PathStyle style) {
  if (style == PathStyle::Pointer) return base + "/" + key;
  return base.empty() ? key : base + "." + key;
}
inline std::string index_path(const std::string& base, size_t i, PathStyle style) {
  return style == PathStyle::Pointer ? base + "/" + std::to_string(i) : base + "[" + std::to_string(i) + "]";
}

/// The JSON document in `text`, or InputError(where, "not valid JSON: <parser's message>").
inline nlohmann::json parse_json_or_throw(std::string_view text, const std::string& where) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, std::string("not valid JSON: ") + e.what());
  }
}

class JsonObject {
 public:
  JsonObject(const nlohmann::json& j, std::string path, PathStyle style = PathStyle::Dotted)
      : j_(j), path_(std::move(path)), style_(style) {
    if (!j_.is_object())
      throw InputError(path_.empty() ? (style_ == PathStyle::Pointer ? "/" : "(top level)") : path_,
                       "must be a JSON object");
  }
  std::string child_path(const std::string& key) const { return join_path(path_, key, style_); }
  PathStyle style() const { return style_; }
  const nlohmann::json& json() const { return j_; }
  const nlohmann::json& at(const std::string& key) const {
    require(key);
    return j_.at(key);
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  const std::string& path() const { return path_; }

  /// Rejects keys outside `allowed` (catches typos such as "optimal_fibre_length_mm").
  void allow_only(const std::set<std::string>& allowed) const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!allowed.count(it.key())) throw InputError(child_path(it.key()), "unknown field");
  }

  JsonObject object(const std::string& key) const {
    require(key);
    return JsonObject(j_.at(key), child_path(key), style_);
  }
  double number(const std::string& key) const {
    require(key);
    const auto& v = j_.at(key);
    if (!v.is_number()) throw InputError(child_path(key), "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) throw InputError(child_path(key), "must be finite");
    return x;
  }
  double number_or(const std::string& key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }
  double positive(const std::string& key) const {
    const double x = number(key);
    if (!(x > 0)) throw InputError(child_path(key), "must be > 0, got " + fmt(x));
    return x;
  }
  double non_negative(const std::string& key) const {
    const double x = number(key);
    if (!(x >= 0)) throw InputError(child_path(key), "must be >= 0, got " + fmt(x));
    return x;
  }
  double in_range(const std::string& key, double lo, double hi) const {
    const double x = number(key);
    if (!(x >= lo && x <= hi))
      throw InputError(child_path(key), "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(x));
    return x;
  }
  std::string string(const std::string& key) const {
    require(key);
    const auto& v = j_.at(key);
    if (!v.is_string()) throw InputError(child_path(key), "must be a string");
    return v.get<std::string>();
  }
  std::string string_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? string(key) : fallback;
  }
  bool boolean_or(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const auto& v = j_.at(key);
    if (!v.is_boolean()) throw InputError(child_path(key), "must be true or false");
    return v.get<bool>();
  }
  Vec3 vec3(const std::string& key) const {
    require(key);
    const auto& v = j_.at(key);
    if (!v.is_array() || v.size() != 3) throw InputError(child_path(key), "must be an array of 3 numbers");
    Vec3 out;
    for (int i = 0; i < 3; ++i) {
      const std::string where = index_path(child_path(key), static_cast<size_t>(i), style_);
      if (!v[i].is_number()) throw InputError(where, "must be a number");
      out[i] = v[i].get<double>();
      if (!std::isfinite(out[i])) throw InputError(where, "must be finite");
    }
    return out;
  }
  static std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
  }

 private:
  void require(const std::string& key) const {
    if (!j_.contains(key)) throw InputError(child_path(key), "is missing");
  }
  const nlohmann::json& j_;
  std::string path_;
  PathStyle style_;
};

}  // namespace eyesim::detail
