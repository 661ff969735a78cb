#include <cmath>
#include <cstdio>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/engine/errors.hpp"

namespace eyesim::clinical {

double unsigned_zero(double x, int decimals) { return std::abs(x) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : x; }

std::string signed_fixed(double x, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.*f", decimals, unsigned_zero(x, decimals));
  return b;
}

}  // namespace eyesim::clinical
