#include "eyesim/engine/errors.hpp"

#include <cmath>

namespace eyesim {

double require_finite(double x, const char* quantity) {
  if (!std::isfinite(x)) throw NonFiniteError(std::string("non-finite value for ") + quantity);
  return x;
}

}  // namespace eyesim
