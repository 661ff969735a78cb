// Hill muscle with a rigid tendon (engine/src/plant/muscle.cpp).
#include "eyesim/engine/muscle.hpp"

#include "eyesim/engine/finalize.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace eyesim {
namespace {

const MuscleParameters& lr() { return test::default_model().right.muscle(Muscle::LR); }

// Path length at which the fibre reads `l_norm` on the force–length curves.
double length_for(const MuscleParameters& m, double l_norm) {
  return m.tendon_slack_length + (l_norm + m.curve_length_offset) * m.optimal_fiber_length;
}

// T = F_max·(a·f_L·f_V + f_PE): a relaxed muscle pulls with its passive force only; activation
// adds F_max·f_L at zero velocity.
TEST(Muscle, TensionIsPassivePlusActive) {
  const MuscleParameters& m = lr();
  const double L = length_for(m, 1.1);
  const MuscleTension relaxed = compute_muscle_tension(m, L, 0.0);
  EXPECT_NEAR(relaxed.norm_fiber_length, 1.1, 1e-12);
  EXPECT_NEAR(relaxed.tension, m.max_isometric_force * m.curves.passive_force_length(1.1), 1e-15);
  const MuscleTension active = compute_muscle_tension(m, L, 0.5);
  EXPECT_NEAR(active.tension - relaxed.tension, 0.5 * m.max_isometric_force * m.curves.active_force_length(1.1),
              1e-15);
  EXPECT_NEAR(active.dtension_dactivation, m.max_isometric_force * m.curves.active_force_length(1.1), 1e-15);
}

// The statics read f_V(0) from the curves' cache: it is the curve's value at rest, also after an
// edit of the force–velocity parameters re-finalizes the eye, and a moving fibre still reads the curve.
TEST(Muscle, ForceVelocityAtRestIsTheCurvesValue) {
  EyeModel eye = test::default_model().right;
  const MuscleParameters& m = eye.muscle(Muscle::LR);
  EXPECT_EQ(m.curves.force_velocity_at_rest, m.curves.force_velocity(0.0));
  eye.muscles[Muscle::LR].force_velocity.max_eccentric_velocity_force_multiplier = 1.8;
  eye.muscles[Muscle::LR].force_velocity.isometric_slope = 3.0;
  eye.muscles[Muscle::LR].force_velocity.concentric_slope_near_vmax = 0.2;
  finalize_eye_model(eye);
  EXPECT_EQ(m.curves.force_velocity_at_rest, m.curves.force_velocity(0.0));
  const double L = length_for(m, 1.0);
  EXPECT_EQ(compute_muscle_tension(m, L, 0.5, 0.0).force_velocity, m.curves.force_velocity(0.0));
  const double v = -0.1 * m.max_contraction_velocity * m.optimal_fiber_length;
  EXPECT_EQ(compute_muscle_tension(m, L, 0.5, v).force_velocity, m.curves.force_velocity(-0.1));
  EXPECT_LT(m.curves.force_velocity(-0.1), m.curves.force_velocity_at_rest);
}

TEST(Muscle, LengthDerivativeMatchesFiniteDifferences) {
  const MuscleParameters& m = lr();
  constexpr double h = 1e-9;  // m
  for (double ln = 0.6; ln < 1.6; ln += 0.05) {
    const double L = length_for(m, ln);
    for (double a : {0.0, 0.3, 1.0}) {
      const double fd = (compute_muscle_tension(m, L + h, a).tension - compute_muscle_tension(m, L - h, a).tension) / (2 * h);
      EXPECT_NEAR(compute_muscle_tension(m, L, a).dtension_dlength, fd, 1e-5 * (1 + std::abs(fd))) << ln;
    }
  }
}

// Shortening lowers force (f_V < 1), lengthening raises it (Hill); the passive part is unaffected.
TEST(Muscle, ForceVelocity) {
  const MuscleParameters& m = lr();
  const double L = length_for(m, 1.0);
  const double vmax = m.max_contraction_velocity * m.optimal_fiber_length;
  const double iso = compute_muscle_tension(m, L, 1.0).tension;
  EXPECT_LT(compute_muscle_tension(m, L, 1.0, -0.5 * vmax).tension, iso);
  EXPECT_GT(compute_muscle_tension(m, L, 1.0, 0.5 * vmax).tension, iso);
  const MuscleTension unloaded = compute_muscle_tension(m, L, 1.0, -vmax);
  EXPECT_NEAR(unloaded.tension, m.max_isometric_force * unloaded.passive_force, 1e-12);
}

// A path shorter than tendon slack + minimum fibre length buckles the rigid tendon: no tension.
// (The model places the curves so that primary position reads 0.88: docs/model.md §Operating point.)
TEST(Muscle, SlackPathCarriesNoTension) {
  const MuscleParameters& m = lr();
  const MuscleTension t = compute_muscle_tension(m, length_for(m, 0.3), 1.0);
  EXPECT_TRUE(t.buckled);
  EXPECT_EQ(t.tension, 0.0);
  EXPECT_EQ(t.dtension_dlength, 0.0);
}

// Elastic tendon (Millard's equilibrium model): at the static fibre length the fibre's isometric
// force equals the tendon's and the fibre does not move; a longer fibre (tendon less stretched than
// the fibre pulls) shortens, a shorter one is pulled longer; a slack tendon carries nothing.
TEST(ElasticTendon, StaticFibreLengthBalancesTendonAndFibre) {
  MuscleParameters m = test::default_model().right.muscle(Muscle::LR);
  m.rigid_tendon = false;
  const double L = m.tendon_slack_length + m.optimal_fiber_length * (1.0 + m.curve_length_offset) + 0.5e-3;
  for (double a : {0.05, 0.3, 1.0}) {
    const double lm = compute_static_fiber_length(m, L, a);
    const ElasticTendonMuscle rest = compute_elastic_tendon_muscle(m, L, lm, a);
    EXPECT_NEAR(rest.fiber_velocity, 0, 1e-9) << a;
    EXPECT_GT(rest.tension, 0);
    // The tendon stretches by less than its strain at F_max while it carries less than F_max.
    if (rest.tension < m.max_isometric_force) EXPECT_LT(L - lm, m.tendon_slack_length * 1.049);
    EXPECT_GT(L - lm, m.tendon_slack_length);
    EXPECT_LT(compute_elastic_tendon_muscle(m, L, lm + 1e-5, a).fiber_velocity, 0) << "longer fibre shortens";
    EXPECT_GT(compute_elastic_tendon_muscle(m, L, lm - 1e-5, a).fiber_velocity, 0) << "shorter fibre lengthens";
    // The tension is the tendon's: F_max·f_T(l_T/l_ts).
    EXPECT_NEAR(rest.tension, m.max_isometric_force * m.curves.tendon_force_length((L - lm) / m.tendon_slack_length), 1e-12);
  }
  const double short_path = m.tendon_slack_length + 0.3 * m.optimal_fiber_length;
  EXPECT_EQ(compute_elastic_tendon_muscle(m, short_path, short_path - m.tendon_slack_length, 0.5).tension, 0.0);
}

}  // namespace
}  // namespace eyesim
