// The main-sequence measurement (engine/src/main_sequence.cpp): saccades land, bigger saccades are
// faster at their peak, and amplitudes outside (0, 40] are refused by name.
#include "eyesim/engine/main_sequence.hpp"

#include <gtest/gtest.h>

#include "eyesim/engine/errors.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

TEST(MainSequence, SaccadesLandAndPeakVelocityGrowsWithAmplitude) {
  const auto ms = compute_main_sequence(test::default_model(), {5, 20});
  ASSERT_EQ(ms.size(), 2u);
  for (const auto& m : ms) {
    EXPECT_NEAR(m.landing_error_deg, 0, 0.5) << m.amplitude_deg;
    EXPECT_GT(m.duration_ms, 10);
    EXPECT_LT(m.peak_velocity_dps, 1000);
  }
  EXPECT_GT(ms[1].peak_velocity_dps, ms[0].peak_velocity_dps);
  EXPECT_GT(ms[1].duration_ms, ms[0].duration_ms);
}

TEST(MainSequence, AmplitudeOutOfRangeIsNamed) {
  for (double a : {0.0, -5.0, 45.0}) {
    try {
      compute_main_sequence(test::default_model(), {a});
      FAIL() << a;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "amplitude_deg");
    }
  }
}

}  // namespace
}  // namespace eyesim
