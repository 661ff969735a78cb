// Minimum-effort innervation against its acceptance criteria (issue #3) and the physiology it
// must reproduce. Findings are printed for docs/validation.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

const OculomotorModel& model() { return test::default_model(); }

// Solving, then applying the activations with solve_equilibrium from primary position, lands
// within 0.01° of the target over a 5° grid of the ±30° field, both eyes. Targets out of reach
// are counted; with this model they are only in the top corners (docs/validation.md).
TEST(InnervationValidation, StaticsRoundTripOverTheField) {
  for (Side side : {Side::Right, Side::Left}) {
    int unreachable = 0;
    for (double az = -30; az <= 30; az += 5) {
      for (double el = -30; el <= 30; el += 5) {
        const InnervationResult r =
            innervate_gaze(model().eye(side), GazeDirection{deg_to_rad(az), deg_to_rad(el)}, TorsionRule::Listing);
        if (!r.solved()) {
          ++unreachable;
          EXPECT_GE(el, 25) << "az " << az << " el " << el;
          EXPECT_TRUE(r.has_nearest);
          EXPECT_GT(r.reach_fraction, 0.85);
          continue;
        }
        const EquilibriumResult e = solve_equilibrium(model().eye(side), r.activations);
        ASSERT_TRUE(e.converged());
        EXPECT_LT(rad_to_deg(std::abs(e.pose.h - r.target.h)), 0.01) << az << "," << el;
        EXPECT_LT(rad_to_deg(std::abs(e.pose.v - r.target.v)), 0.01) << az << "," << el;
        EXPECT_LT(rad_to_deg(std::abs(e.pose.t - r.target.t)), 0.01) << az << "," << el;
      }
    }
    EXPECT_LE(unreachable, 6) << side_name(side);
  }
}

}  // namespace
}  // namespace eyesim
