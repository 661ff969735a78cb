#pragma once
// Shared helpers for the engine tests.
#include <random>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::test {

/// The default model, loaded once (models are immutable, so sharing is safe).
inline const OculomotorModel& default_model() {
  static const OculomotorModel model = load_builtin_model(default_model_name());
  return model;
}

inline double deg(double d) { return units::deg_to_rad(d); }

/// Reproducible random poses within ±limit_deg in each Fick angle (torsion within ±15°).
inline FickAngles random_pose(std::mt19937& rng, double limit_deg) {
  std::uniform_real_distribution<double> u(-limit_deg, limit_deg), ut(-15, 15);
  return {deg(u(rng)), deg(u(rng)), deg(ut(rng))};
}

}  // namespace eyesim::test
