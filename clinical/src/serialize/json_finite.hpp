#pragma once
// Private to the serializers: the finiteness check of a JSON document before it is written.
#include <nlohmann/json.hpp>
#include <string>

namespace eyesim::clinical::detail {
/// Throws NonFiniteError naming the path ("charts[0].points[3].deviation.hd") of the first NaN or
/// infinite number in `j`.
void require_finite_json(const nlohmann::json& j, const std::string& path = "");
}  // namespace eyesim::clinical::detail
