#include <cmath>
#include <cstdio>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/engine/errors.hpp"
#include "json_finite.hpp"

namespace eyesim::clinical {

double unsigned_zero(double x, int decimals) { return std::abs(x) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : x; }

std::string signed_fixed(double x, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.*f", decimals, unsigned_zero(x, decimals));
  return b;
}

namespace detail {
void require_finite_json(const nlohmann::json& j, const std::string& path) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw NonFiniteError("non-finite value at " + (path.empty() ? std::string("(top)") : path));
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it)
      require_finite_json(it.value(), path.empty() ? it.key() : path + "." + it.key());
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) require_finite_json(j[i], path + "[" + std::to_string(i) + "]");
}
}  // namespace detail

}  // namespace eyesim::clinical
