// The per-eye and per-patient fields of the patient file beyond disorders and surgeries:
// `innervation_routing` (the 6×6 matrix from nerve commands to muscles, rows = muscles LR, MR, SR,
// IR, SO, IO; columns = the healthy command of each muscle) and `ipd_mm`. What a clinician would
// check: a routing is how Duane syndromes are written, so a routing written by hand must behave
// like the Duane disorder it spells out; the IPD places the eyes and matters for near targets, not
// for a Hess chart at infinity.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "eyesim/engine/excitation.hpp"
#include "hess_test_support.hpp"

namespace eyesim::clinical::test {
namespace {

constexpr double kSameModelDeg = 1e-6;  // two routes to one model: see muscle_edits_test.cpp

// Rows/columns in the order LR, MR, SR, IR, SO, IO.
std::string routing_json(double lr_from_lr, double lr_from_mr) {
  return R"({"innervation_routing": [[)" + std::to_string(lr_from_lr) + ", " + std::to_string(lr_from_mr) +
         R"(, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1]]})";
}

// The identity routing is "no routing": the same innervation map and the same chart, to the bit.
TEST(InnervationRouting, IdentityEqualsNoRouting) {
  const Patient with = patient_with_eyes(routing_json(1, 0)), without = patient_with_eyes("{}");
  EXPECT_TRUE(build_patient_eyes(with, "").right.innervation.routing.isIdentity(0));
  const Charts a = hess_of(with), b = hess_of(without);
  EXPECT_EQ(max_chart_difference_deg(a.left_fixing, b.left_fixing), 0.0);
  EXPECT_EQ(max_chart_difference_deg(a.right_fixing, b.right_fixing), 0.0);
}

// A routing that also sends the MR command to the LR (row LR, column MR = 0.5) is Duane type 2 of
// severity 0.5 written by hand: the same map and chart; the LR fires with the MR, so adduction is
// limited — exo in left gaze (the right eye adducting), worse than in primary — and abduction is
// not (aligned within 1° in right gaze). Only the right eye's map changes.
TEST(InnervationRouting, MedialRectusCommandToTheLateralRectusIsDuaneTwo) {
  const Patient routed = patient_with_eyes(routing_json(1, 0.5));
  const PatientEyes eyes = build_patient_eyes(routed, "");
  EXPECT_EQ(eyes.right.innervation.routing(static_cast<int>(Muscle::LR), static_cast<int>(Muscle::MR)), 0.5);
  EXPECT_TRUE(eyes.left.innervation.routing.isIdentity(0));
  const Charts h = hess_of(routed, nine_position_targets());
  const Charts duane = hess_of(patient_with_eyes(R"({"disorders": [{"type": "duane", "duane_type": 2, "severity": 0.5}]})"),
                               nine_position_targets());
  EXPECT_LT(max_chart_difference_deg(h.left_fixing, duane.left_fixing), kSameModelDeg);
  EXPECT_LT(max_chart_difference_deg(h.right_fixing, duane.right_fixing), kSameModelDeg);
  for (const HessChart* c : {&h.left_fixing, &h.right_fixing}) {
    EXPECT_LT(deg(at(*c, -15, 0).hd), -3.0);
    EXPECT_LT(deg(at(*c, -15, 0).hd), deg(at(*c, 0, 0).hd) - 1.0);
    EXPECT_LT(std::abs(deg(at(*c, 15, 0).hd)), 1.0);
  }
  // The routing comes before the disorders: a routing plus a Duane 2 adds the co-innervation.
  const Patient both = patient_with_eyes(
      R"({"innervation_routing": [[1, 0.5, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 0, 0, 0, 1]],
          "disorders": [{"type": "duane", "duane_type": 2, "severity": 0.5}]})");
  EXPECT_EQ(build_patient_eyes(both, "").right.innervation.routing(static_cast<int>(Muscle::LR), static_cast<int>(Muscle::MR)), 1.0);
}

// The LR getting only 30 % of its own command (row LR, column LR = 0.3) is Duane type 1 of severity
// 0.7: limited abduction — eso growing into right gaze — with the same chart as the disorder.
TEST(InnervationRouting, LessOfItsOwnCommandIsDuaneOne) {
  const Charts h = hess_of(patient_with_eyes(routing_json(0.3, 0)), nine_position_targets());
  const Charts duane = hess_of(patient_with_eyes(R"({"disorders": [{"type": "duane", "duane_type": 1, "severity": 0.7}]})"),
                               nine_position_targets());
  EXPECT_LT(max_chart_difference_deg(h.left_fixing, duane.left_fixing), kSameModelDeg);
  EXPECT_GT(deg(at(h.left_fixing, 15, 0).hd), deg(at(h.left_fixing, -15, 0).hd) + 3.0);
  EXPECT_GT(deg(at(h.left_fixing, 15, 0).hd), 2.0);
}

// The IPD places the eyes: globe centres at (±IPD/2, 0, 0) in the head frame (x = patient's
// right), 62 mm by default. Choice documented here: the Hess–Lancaster procedure is defined for
// targets at infinity (directions, DESIGN.md §4), so the IPD does not enter it — a patient's chart
// is the same to the bit for any IPD, and the eye models (muscles, globe) are unchanged. What the
// IPD does change is the direction in which each eye must look at a near target (vergence): at
// 1/3 m straight ahead each eye adducts by atan(IPD/2 / d), 5.3° for 62 mm, more for wider-set eyes.
TEST(Ipd, PlacesTheEyesAndMattersOnlyForNearTargets) {
  const std::string vi = R"({"disorders": [{"type": "nerve_palsy", "nerve": "VI", "severity": 0.5}]})";
  const Patient narrow = patient_with_eyes(vi, "{}", R"("ipd_mm": 54, )");
  const Patient wide = patient_with_eyes(vi, "{}", R"("ipd_mm": 70, )");
  const Patient deflt = patient_with_eyes(vi);
  const PatientEyes n = build_patient_eyes(narrow, ""), w = build_patient_eyes(wide, ""), d = build_patient_eyes(deflt, "");
  constexpr double kPositionTol = 1e-15;  // m; IPD/2 in floating point
  EXPECT_NEAR(n.base.p_HEye(Side::Right).x(), 0.027, kPositionTol);
  EXPECT_NEAR(n.base.p_HEye(Side::Left).x(), -0.027, kPositionTol);
  EXPECT_NEAR(w.base.p_HEye(Side::Right).x(), 0.035, kPositionTol);
  EXPECT_NEAR(d.base.p_HEye(Side::Right).x(), 0.031, kPositionTol);
  for (const PatientEyes* e : {&n, &w})
    for (Side s : {Side::Right, Side::Left}) {
      EXPECT_EQ(e->base.p_HEye(s).y(), 0.0);
      EXPECT_EQ(e->base.p_HEye(s).z(), 0.0);
      for (Muscle m : kAllMuscles) {
        EXPECT_EQ(e->eye(s).model.muscles[m].p_EIns, d.eye(s).model.muscles[m].p_EIns);
        EXPECT_EQ(e->eye(s).model.muscles[m].p_OPul, d.eye(s).model.muscles[m].p_OPul);
      }
    }
  const Charts cn = hess_of(narrow), cw = hess_of(wide);
  EXPECT_EQ(max_chart_difference_deg(cn.left_fixing, cw.left_fixing), 0.0);
  EXPECT_EQ(max_chart_difference_deg(cn.right_fixing, cw.right_fixing), 0.0);

  constexpr double kNear = 1.0 / 3;  // m, reading distance
  for (const PatientEyes* e : {&n, &w, &d}) {
    const double ipd = e->base.interpupillary_distance;
    const GazeDirection right = eye_gaze_towards(Side::Right, GazeDirection{0, 0}, kNear, ipd);
    const GazeDirection left = eye_gaze_towards(Side::Left, GazeDirection{0, 0}, kNear, ipd);
    const double expected = std::atan(0.5 * ipd / kNear);
    EXPECT_NEAR(right.az, -expected, 1e-12);  // the right eye looks left (nasally) ...
    EXPECT_NEAR(left.az, expected, 1e-12);    // ... and the left eye right
  }
  EXPECT_GT(-eye_gaze_towards(Side::Right, {0, 0}, kNear, w.base.interpupillary_distance).az,
            -eye_gaze_towards(Side::Right, {0, 0}, kNear, n.base.interpupillary_distance).az + units::deg_to_rad(1));
}

}  // namespace
}  // namespace eyesim::clinical::test
