// The cross-check against OpenSim (issue #7; docs/validation.md §OpenSim cross-check): UPAT v4,
// imported from its .osim, driven open-loop by the controls OpenSim 4.0 recorded, and again with
// the recorded activations prescribed; its right eye against the recorded coordinates.
#include <gtest/gtest.h>

#include <cstdio>

#include "eyesim/engine/opensim_replay.hpp"

namespace eyesim {
namespace {

// The goals: within 0.2° RMS and 0.5° maximum for each coordinate, both replays.
TEST(OpenSimCrossCheck, UpatReplayAgreesWithOpenSim) {
  const std::vector<ValidationRow> rows = run_opensim_crosscheck();
  ASSERT_EQ(rows.size(), 13u);
  for (const ValidationRow& r : rows) {
    EXPECT_TRUE(r.pass) << r.id << ": " << r.ours << " " << r.unit;
    std::printf("%-50s %.4f %s\n", r.id.c_str(), r.ours, r.unit.c_str());
  }
}

// The replay really moves the eye where OpenSim's did (≈ +15° adduction, −15° depression): the
// agreement is not that of two resting eyes.
TEST(OpenSimCrossCheck, ReplayReachesTheRecordedFixation) {
  const UpatReferenceRun run = load_upat_reference_run();
  const OpenSimReplay r = replay_opensim_run(run.imported, run.controls, run.states, false);
  ASSERT_TRUE(r.completed);
  ASSERT_EQ(r.time.size(), run.states.rows.size());
  EXPECT_NEAR(r.ours.back()[0], 0.2604, 0.005);   // r_eye_add_abd [rad]
  EXPECT_NEAR(r.ours.back()[1], -0.2605, 0.005);  // r_eye_sup_inf
  EXPECT_NEAR(r.theirs.back()[0], 0.26037779, 1e-8);
}

}  // namespace
}  // namespace eyesim
