#pragma once
// The last check before a JSON document leaves eyesim (CLI --json, the server, the serializers):
// no NaN or infinity reaches a chart, a report or a client. Include it from .cpp files only (it
// pulls in nlohmann/json).
#include <nlohmann/json.hpp>
#include <cmath>
#include <string>

#include "eyesim/engine/errors.hpp"

namespace eyesim::detail {

/// Throws NonFiniteError naming the path ("charts[0].points[3].deviation.hd") of the first NaN or
/// infinite number in `j`.
inline void require_finite_json(const nlohmann::json& j, const std::string& path = "") {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw NonFiniteError("non-finite value at " + (path.empty() ? std::string("(top)") : path));
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it)
      require_finite_json(it.value(), path.empty() ? it.key() : path + "." + it.key());
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) require_finite_json(j[i], path + "[" + std::to_string(i) + "]");
}

}  // namespace eyesim::detail
