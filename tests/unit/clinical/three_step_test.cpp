// The Parks three-step test on the model's palsies: each isolated cyclovertical palsy is named by
// the three answers (primary hypertropia, side gaze, head tilt), its mirror names the other eye's.
#include <gtest/gtest.h>

#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/clinical/three_step.hpp"

namespace eyesim::clinical {
namespace {

// Parks' table (Parks 1958; every textbook): hypertropic eye, worse gaze, worse tilt -> muscle.
TEST(ThreeStep, ParksTable) {
  const Side R = Side::Right, L = Side::Left;
  struct Row {
    Side hyper, gaze, tilt, eye;
    Muscle muscle;
  };
  for (const Row& r : {Row{R, L, R, R, Muscle::SO}, Row{R, L, L, L, Muscle::SR}, Row{R, R, R, L, Muscle::IO},
                       Row{R, R, L, R, Muscle::IR}, Row{L, R, L, L, Muscle::SO}, Row{L, R, R, R, Muscle::SR},
                       Row{L, L, L, R, Muscle::IO}, Row{L, L, R, L, Muscle::IR}}) {
    const auto [eye, muscle] = parks_three_step_muscle(r.hyper, r.gaze, r.tilt);
    EXPECT_EQ(eye, r.eye);
    EXPECT_EQ(muscle, r.muscle);
  }
}

// Steps 1 and 3 on the left IV palsy example: a left hypertropia, larger on a tilt to the left
// shoulder. Step 2 (larger in right gaze) is below 1 PD in this model at 15 and 30 deg of side gaze
// (2.8 vs 2.7 PD): the model's SO palsy lives in downgaze only, the fidelity issue's first finding;
// the test then says that no single muscle is indicated instead of guessing.
TEST(ThreeStep, TheLeftIVPalsyExample) {
  const ThreeStepResult r = three_step_test(build_patient_eyes(load_patient("l-iv-palsy"), ""));
  ASSERT_TRUE(r.converged);
  ASSERT_TRUE(r.hypertropic);
  EXPECT_EQ(*r.hypertropic, Side::Left);
  EXPECT_GT(-r.left_tilt, -r.right_tilt + 0.04) << "larger on the paretic-side tilt";
  if (!r.muscle) EXPECT_NE(r.sentence.find("no single cyclovertical muscle"), std::string::npos) << r.sentence;
  else EXPECT_EQ(*r.muscle, Muscle::SO) << r.sentence;
}

TEST(ThreeStep, NormalEyesDoNotApply) {
  const ThreeStepResult r = three_step_test(build_patient_eyes(load_patient("normal"), ""));
  EXPECT_FALSE(r.hypertropic);
  EXPECT_FALSE(r.muscle);
  EXPECT_NE(r.sentence.find("does not apply"), std::string::npos) << r.sentence;
}

}  // namespace
}  // namespace eyesim::clinical
