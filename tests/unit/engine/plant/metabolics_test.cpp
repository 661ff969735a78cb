// Umberger 2003 metabolics (engine/src/plant/metabolics.cpp).
#include "eyesim/engine/metabolics.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace eyesim {
namespace {

// m = F_max/σ·ρ·l_opt: the UPAT lateral rectus (1.4710 N, 48.98 mm) weighs 0.305 g
// (reference/model-physics.md §2.9).
TEST(Metabolics, MuscleMassFromSpecificTension) {
  MuscleParameters m;
  m.max_isometric_force = 1.4710;
  m.optimal_fiber_length = 0.04898;
  EXPECT_NEAR(compute_muscle_mass(m, MetabolicParameters{}) * 1e3, 0.305, 0.0005);
}

const MuscleParameters& lr() { return test::default_model().right.muscle(Muscle::LR); }

// Static hold at optimal length: S·A^0.6·h_AM per kg, h_AM = 1.28·%FT + 25 (%FT = 85).
TEST(Metabolics, StaticHoldActivationMaintenanceHeat) {
  const MetabolicParameters p;
  const double mass = compute_muscle_mass(lr(), p);
  const MetabolicRate r = compute_metabolic_rate(lr(), p, 0.5, 0.5, 0.95, 0.0, 0.0);
  EXPECT_NEAR(r.total, mass * 1.5 * std::pow(0.5, 0.6) * (128 * 0.85 + 25), 1e-12);
  EXPECT_EQ(r.work, 0.0);
  const StaticMetabolicTerms s = compute_static_metabolic_rate(lr(), p, 0.5, 0.95);
  EXPECT_NEAR(s.rate, r.total, 1e-12);
  // A relaxed muscle still costs the minimum heat rate, 1 W/kg.
  EXPECT_NEAR(compute_static_metabolic_rate(lr(), p, 0.0, 0.9).rate, mass * 1.0, 1e-15);
}

// Shortening adds heat and positive work; lengthening absorbs work; the total never goes negative.
TEST(Metabolics, ShorteningAndLengthening) {
  const MetabolicParameters p;
  const double v = 0.2 * lr().max_contraction_velocity * lr().optimal_fiber_length;
  const MetabolicRate iso = compute_metabolic_rate(lr(), p, 0.8, 0.8, 0.95, 0.0, 0.4);
  const MetabolicRate sh = compute_metabolic_rate(lr(), p, 0.8, 0.8, 0.95, -v, 0.4);
  const MetabolicRate le = compute_metabolic_rate(lr(), p, 0.8, 0.8, 0.95, +v, 0.4);
  EXPECT_GT(sh.shortening, 0);
  EXPECT_NEAR(sh.work, 0.4 * v, 1e-15);
  EXPECT_GT(sh.total, iso.total);
  EXPECT_LT(le.work, 0);
  EXPECT_GE(le.total, 0);
}

// The smoothed objective and its derivatives agree (it is what Ipopt differentiates).
TEST(Metabolics, SmoothObjectiveDerivatives) {
  const MetabolicParameters p;
  for (double a : {0.01, 0.1, 0.4, 0.9}) {
    const double h = 1e-6;
    const auto s = compute_static_metabolic_rate(lr(), p, a, 0.9);
    const auto sp = compute_static_metabolic_rate(lr(), p, a + h, 0.9);
    const auto sm = compute_static_metabolic_rate(lr(), p, a - h, 0.9);
    EXPECT_NEAR(s.d_smooth, (sp.smooth - sm.smooth) / (2 * h), 1e-7 * (1 + std::abs(s.d_smooth)));
    EXPECT_NEAR(s.d2_smooth, (sp.d_smooth - sm.d_smooth) / (2 * h), 1e-5 * (1 + std::abs(s.d2_smooth)));
  }
}

}  // namespace
}  // namespace eyesim
