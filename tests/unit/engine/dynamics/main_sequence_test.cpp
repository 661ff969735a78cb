// The main-sequence measurement (engine/src/dynamics/main_sequence.cpp): saccades land and hold, bigger
// saccades are faster at their peak (saturating), and amplitudes outside (0, 40] are refused by name.
#include "eyesim/engine/main_sequence.hpp"

#include <gtest/gtest.h>

#include "eyesim/engine/errors.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

// The main sequence's shape: peak velocity grows with amplitude and saturates (it gains less per
// degree from 15 to 30° than from 5 to 15°), duration grows; every saccade stops within 0.5° of
// its target and then drifts less than 0.1° in 500 ms.
TEST(MainSequence, SaccadesLandAndPeakVelocitySaturatesWithAmplitude) {
  const auto ms = compute_main_sequence(test::default_model(), {5, 15, 30});
  ASSERT_EQ(ms.size(), 3u);
  for (const auto& m : ms) {
    EXPECT_LT(m.landing_error_deg, 0.5) << m.amplitude_deg;
    EXPECT_LT(m.drift_deg, 0.1) << m.amplitude_deg;
    EXPECT_GT(m.duration_ms, 10);
    EXPECT_LT(m.peak_velocity_dps, 1000);
  }
  EXPECT_GT(ms[1].peak_velocity_dps, ms[0].peak_velocity_dps);
  EXPECT_GT(ms[2].peak_velocity_dps, ms[1].peak_velocity_dps);
  EXPECT_LT((ms[2].peak_velocity_dps - ms[1].peak_velocity_dps) / 15, (ms[1].peak_velocity_dps - ms[0].peak_velocity_dps) / 10);
  EXPECT_GT(ms[1].duration_ms, ms[0].duration_ms);
  EXPECT_GT(ms[2].duration_ms, ms[1].duration_ms);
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
