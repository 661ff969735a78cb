// Input construction (engine/src/dynamics/excitation.cpp): the pursuit command leads the target by T·speed
// along the motion for exactly the ramp's duration, and degenerate pursuits are refused.
#include "eyesim/engine/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {
namespace {

using units::deg_to_rad;

TEST(Excitation, PursuitKeyframesLeadByTimeConstantTimesSpeed) {
  const GazeDirection from{deg_to_rad(-6), 0}, to{deg_to_rad(6), deg_to_rad(5)};  // 13° diagonal
  const double speed = deg_to_rad(26), T = 0.2;
  const auto k = make_pursuit_keyframes(from, to, speed, 0.05, T);
  ASSERT_EQ(k.size(), 4u);
  EXPECT_DOUBLE_EQ(k[0].gaze.az, from.az);
  EXPECT_DOUBLE_EQ(k[1].time, 0.05);
  EXPECT_NEAR(k[2].time - k[1].time, 0.5, 1e-12);  // 13° at 26 °/s
  EXPECT_TRUE(k[2].ramp);
  EXPECT_FALSE(k[3].ramp);
  EXPECT_DOUBLE_EQ(k[3].gaze.el, to.el);
  // The lead: T·speed = 5.2° along (12, 5)/13.
  EXPECT_NEAR(k[1].gaze.az - from.az, deg_to_rad(5.2 * 12 / 13), 1e-12);
  EXPECT_NEAR(k[2].gaze.el - to.el, deg_to_rad(5.2 * 5 / 13), 1e-12);
}

TEST(Excitation, DegeneratePursuitsAreRefused) {
  const GazeDirection g{deg_to_rad(10), 0};
  EXPECT_THROW(make_pursuit_keyframes(g, g, deg_to_rad(20)), InputError);
  EXPECT_THROW(make_pursuit_keyframes({0, 0}, {deg_to_rad(38), 0}, deg_to_rad(50)), InputError);  // lead > 40°
}

}  // namespace
}  // namespace eyesim
