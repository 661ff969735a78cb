// The patient file's free per-muscle edits (`/eyes/<side>/muscles/<M>`, clinical/src/patient_eyes.cpp)
// move the Hess–Lancaster chart the way a strabismologist expects: a weaker muscle gives the
// deviation opposite to its action, growing into its field of action and larger with the paretic
// eye fixing; a stiffer one limits the movement away from it; a slacker one (longer tendon or
// fibres, insertion moved back) acts like a recession, a tighter one like a resection; a displaced
// pulley or insertion gives the muscle a new direction of pull. All on the right eye, with the left
// eye's mirror checked for a few. Signs (SEE++, docs/clinical.md): HD + = eso; VD + = right eye
// higher in the left-fixing chart, left eye lower in the right-fixing chart (a right hypertropia is
// + in both); torsion + = incyclo. The left-fixing chart plots the right eye (primary deviation of a
// right-eye disorder), the right-fixing chart the left eye (secondary deviation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hess_test_support.hpp"

namespace eyesim::clinical::test {
namespace {

// Deviations compared with a clinically meaningful size: 1° ≈ 1.7 Δ, about what a cover test or a
// Hess screen resolves; smaller amounts are asserted only as signs of well-separated numbers.
constexpr double kClinicalDeg = 1.0;
// Step (A) stops at 1e-6 rad of fixation error and the statics at 1e-10 N·m: two routes to the
// same model must give the same chart to well below the chart's 0.01° resolution.
constexpr double kSameModelDeg = 1e-6;

std::string edit_block(const char* muscle, const std::string& edit) {
  return std::string(R"({"muscles": {")") + muscle + R"(": {)" + edit + "}}}";
}
Charts charts_with_right_edit(const char* muscle, const std::string& edit) {
  return hess_of(patient_with_eyes(edit_block(muscle, edit)), nine_position_targets());
}

// What a weakness of each muscle of the right eye looks like on the chart: the component (HD or
// VD) and the sign s such that s·component > 0 is the deviation the weakness gives (the eye
// drifts away from the muscle's action), the diagnostic position of the muscle (its field of
// action, right eye: abduction = patient's right = az > 0) and the opposite position, and the
// smallest primary-position deviation (°) a 50 % loss must give. The obliques act mostly in
// up/down gaze from the primary position, so their primary deviation is small (~1°).
struct MuscleSign {
  const char* muscle;
  bool horizontal;   // HD (else VD)
  double s;          // sign of the weakness deviation in s·component
  double field_az, field_el;        // diagnostic position [deg]
  double opposite_az, opposite_el;  // where the muscle is least needed
  double min_primary_deg;
};
const MuscleSign kWeakness[] = {
    {"LR", true, +1, 15, 0, -15, 0, 2.0},     // eso, worst in right gaze
    {"MR", true, -1, -15, 0, 15, 0, 2.0},     // exo, worst in left gaze
    {"SR", false, -1, 15, 15, 15, -15, 2.0},  // right hypotropia, worst up and out
    {"IR", false, +1, 15, -15, 15, 15, 2.0},  // right hypertropia, worst down and out
    {"SO", false, +1, -15, -15, -15, 15, 0.5},  // right hypertropia, worst down and in
    {"IO", false, -1, -15, 15, -15, -15, 0.5},  // right hypotropia, worst up and in
};

double signed_dev(const MuscleSign& m, const HessPoint& p) { return m.s * deg(m.horizontal ? p.hd : p.vd); }

class WeakMuscle : public ::testing::TestWithParam<std::tuple<MuscleSign, const char*>> {};

// A 50 % weaker muscle (its nerve delivering half the command, or its fibres producing half the
// active force): the deviation opposite to its action in primary position, larger in its field
// of action than in primary position, much larger there than in the opposite field, and larger
// with the paretic eye fixing (secondary deviation) — the textbook paretic pattern.
TEST_P(WeakMuscle, DeviatesAwayFromItsActionGrowingIntoItsField) {
  const auto& [m, edit] = GetParam();
  const Charts h = charts_with_right_edit(m.muscle, edit);
  const double primary = signed_dev(m, at(h.left_fixing, 0, 0));
  const double secondary = signed_dev(m, at(h.right_fixing, 0, 0));
  EXPECT_GT(primary, m.min_primary_deg);
  EXPECT_GT(secondary, primary);
  for (const HessChart* c : {&h.left_fixing, &h.right_fixing}) {
    SCOPED_TRACE(c == &h.left_fixing ? "left fixing" : "right fixing");
    const double field = signed_dev(m, at(*c, m.field_az, m.field_el));
    const double opposite = signed_dev(m, at(*c, m.opposite_az, m.opposite_el));
    EXPECT_GT(field, signed_dev(m, at(*c, 0, 0)));
    EXPECT_GT(field, opposite + kClinicalDeg);
    for (const auto& p : c->points) EXPECT_TRUE(p.converged && p.reachable);
  }
}

INSTANTIATE_TEST_SUITE_P(AllMuscles, WeakMuscle,
                         ::testing::Combine(::testing::ValuesIn(kWeakness),
                                            ::testing::Values(R"("innervation_scale": 0.5)", R"("contractile_scale": 0.5)")),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param).muscle) +
                                  (std::string(std::get<1>(info.param)).find("innervation") != std::string::npos
                                       ? "_innervation"
                                       : "_contractile");
                         });

// In statics half the command and half the active force per command are the same force (tension
// = F_max·(k_a·a·f_L·f_V + k_p·f_PE)) as long as the command stays below the activation cap, which
// it does in the inner field: the two edits give the same chart.
TEST(MuscleEdits, InnervationAndContractileScalesAgreeInStatics) {
  for (const MuscleSign& m : kWeakness) {
    const Charts a = charts_with_right_edit(m.muscle, R"("innervation_scale": 0.5)");
    const Charts b = charts_with_right_edit(m.muscle, R"("contractile_scale": 0.5)");
    EXPECT_LT(max_chart_difference_deg(a.left_fixing, b.left_fixing), kSameModelDeg) << m.muscle;
    EXPECT_LT(max_chart_difference_deg(a.right_fixing, b.right_fixing), kSameModelDeg) << m.muscle;
  }
}

// A stronger muscle (contractile 1.5) gives the opposite deviation to a weaker one: exo for the
// LR, eso for the MR, right hypertropia for the SR, hypotropia for the IR.
TEST(MuscleEdits, StrongerMuscleDeviatesTowardsItsAction) {
  for (const MuscleSign& m : kWeakness) {
    if (std::string(m.muscle) == "SO" || std::string(m.muscle) == "IO") continue;  // ~1°: see below
    const Charts h = charts_with_right_edit(m.muscle, R"("contractile_scale": 1.5)");
    EXPECT_LT(signed_dev(m, at(h.left_fixing, 0, 0)), -m.min_primary_deg) << m.muscle;
  }
  for (const char* oblique : {"SO", "IO"}) {  // their overaction shows in up/down gaze
    const MuscleSign& m = *std::find_if(std::begin(kWeakness), std::end(kWeakness),
                                        [&](const MuscleSign& x) { return std::string(x.muscle) == oblique; });
    const Charts h = charts_with_right_edit(m.muscle, R"("contractile_scale": 1.5)");
    EXPECT_LT(signed_dev(m, at(h.left_fixing, m.field_az, m.field_el)), -kClinicalDeg) << oblique;
    EXPECT_LT(signed_dev(m, at(h.left_fixing, 0, 0)), 0) << oblique;
  }
}

// F_max scales the active and the passive force alike: max_force_scale 0.5 is exactly
// contractile_scale 0.5 with passive_stiffness_scale 0.5. A right LR that lost half of both gives
// an esodeviation in every position, larger in primary position than the loss of contraction alone
// (its passive pull, which holds the eye out at rest, is gone too).
TEST(MuscleEdits, MaxForceScaleIsActiveAndPassiveTogether) {
  for (const MuscleSign& m : kWeakness) {
    const Charts a = charts_with_right_edit(m.muscle, R"("max_force_scale": 0.5)");
    const Charts b = charts_with_right_edit(m.muscle, R"("contractile_scale": 0.5, "passive_stiffness_scale": 0.5)");
    EXPECT_LT(max_chart_difference_deg(a.left_fixing, b.left_fixing), kSameModelDeg) << m.muscle;
    EXPECT_LT(max_chart_difference_deg(a.right_fixing, b.right_fixing), kSameModelDeg) << m.muscle;
    EXPECT_GT(signed_dev(m, at(a.left_fixing, 0, 0)), m.min_primary_deg) << m.muscle;
  }
  const Charts lr = charts_with_right_edit("LR", R"("max_force_scale": 0.5)");
  const Charts lr_active = charts_with_right_edit("LR", R"("contractile_scale": 0.5)");
  for (const HessChart* c : {&lr.left_fixing, &lr.right_fixing})
    for (const auto& p : c->points) EXPECT_GT(deg(p.hd), 2.0) << deg(p.target.az) << "," << deg(p.target.el);
  EXPECT_GT(deg(at(lr.left_fixing, 0, 0).hd), deg(at(lr_active.left_fixing, 0, 0).hd) + kClinicalDeg);
}

// A stiffer (fibrotic) muscle limits the movement away from it: a stiff right LR limits adduction
// (exo, much worse in left gaze), a stiff MR limits abduction (eso, worse in right gaze), a stiff SR
// limits depression (right eye high, worse in downgaze). A softer LR lets the MR pull the eye in
// (eso). `passive_stiffness_scale` 3 is the `restriction` disorder of severity 0.5 (×(1 + 4s)).
TEST(MuscleEdits, StifferMuscleLimitsTheOppositeMovement) {
  const Charts lr = charts_with_right_edit("LR", R"("passive_stiffness_scale": 3)");
  const Charts mr = charts_with_right_edit("MR", R"("passive_stiffness_scale": 3)");
  const Charts sr = charts_with_right_edit("SR", R"("passive_stiffness_scale": 3)");
  for (const HessChart* c : {&lr.left_fixing, &lr.right_fixing}) {
    EXPECT_LT(deg(at(*c, -15, 0).hd), -5.0);
    EXPECT_LT(deg(at(*c, -15, 0).hd), deg(at(*c, 15, 0).hd) - 5.0);
  }
  for (const HessChart* c : {&mr.left_fixing, &mr.right_fixing}) {
    EXPECT_GT(deg(at(*c, 15, 0).hd), 5.0);
    EXPECT_GT(deg(at(*c, 15, 0).hd), deg(at(*c, -15, 0).hd) + 5.0);
  }
  for (const HessChart* c : {&sr.left_fixing, &sr.right_fixing}) {
    EXPECT_GT(deg(at(*c, 0, -15).vd), 5.0);
    EXPECT_GT(deg(at(*c, 0, -15).vd), deg(at(*c, 0, 15).vd) + 5.0);
  }
  const Charts soft = charts_with_right_edit("LR", R"("passive_stiffness_scale": 0.3)");
  EXPECT_GT(deg(at(soft.left_fixing, 0, 0).hd), 2.0);
  EXPECT_GT(deg(at(soft.left_fixing, -15, 0).hd), deg(at(soft.left_fixing, 15, 0).hd));

  const Patient restriction = patient_with_eyes(
      R"({"disorders": [{"type": "restriction", "muscle": "LR", "severity": 0.5}]})");
  const Charts r = hess_of(restriction, nine_position_targets());
  EXPECT_LT(max_chart_difference_deg(r.left_fixing, lr.left_fixing), kSameModelDeg);
  EXPECT_LT(max_chart_difference_deg(r.right_fixing, lr.right_fixing), kSameModelDeg);
}

// Length of the muscle–tendon unit: a longer tendon (or longer optimal fibres) leaves the muscle
// slack at the same path length — it weakens like a recession, the deviation of a weakness; a
// shorter one tightens it like a resection, the opposite deviation; monotonic in mm. For every
// muscle of the right eye. A plication of 2 mm is exactly a 2 mm shorter tendon.
TEST(MuscleEdits, LongerTendonOrFibresWeakenShorterTighten) {
  for (const MuscleSign& m : kWeakness) {
    SCOPED_TRACE(m.muscle);
    const double threshold = m.min_primary_deg / 2;  // 2 mm is a modest amount
    for (const char* key : {"tendon_length_change_mm", "optimal_fiber_length_change_mm"}) {
      SCOPED_TRACE(key);
      // The IO's tendon is 1.33 mm long: shorten it by 1 mm at most (a tendon cannot go below 0).
      const bool short_tendon = std::string(m.muscle) == "IO" && std::string(key) == "tendon_length_change_mm";
      const std::vector<double> amounts =
          short_tendon ? std::vector<double>{-1.0, 1.0, 2.0, 3.0} : std::vector<double>{-3.0, -2.0, -1.0, 1.0, 2.0, 3.0};
      double previous = -1e9;
      for (double mm : amounts) {
        const Charts h = charts_with_right_edit(m.muscle, "\"" + std::string(key) + "\": " + std::to_string(mm));
        const double d = signed_dev(m, at(h.left_fixing, 0, 0));
        EXPECT_GT(d, previous) << mm << " mm";  // slacker = more of the weakness deviation
        previous = d;
        if (mm == 2.0) EXPECT_GT(d, threshold);
        if (mm == -2.0) EXPECT_LT(d, -threshold);
        if (mm == -1.0) EXPECT_LT(d, 0.0);
      }
    }
  }
  const Charts tendon = charts_with_right_edit("LR", R"("tendon_length_change_mm": -2)");
  const Charts plication = hess_of(
      patient_with_eyes(R"({"surgeries": [{"type": "plication", "muscle": "LR", "mm": 2}]})"), nine_position_targets());
  EXPECT_LT(max_chart_difference_deg(tendon.left_fixing, plication.left_fixing), kSameModelDeg);
}

// A horizontal rectus insertion moved back on the globe (canonical −y, re-projected onto it) acts
// like a recession: the muscle is weaker — eso for the LR, exo for the MR, growing with the mm.
// Moved up (+z), a horizontal rectus gets an elevating component (the Knapp principle): the right
// eye is higher (VD > 0 in both charts); the LR moved up is moved the way an intorsion would carry
// its insertion, so like a tangential shift towards intorsion it leaves the eye excyclo, and the MR
// moved up (the extorsion way on the nasal side) incyclo.
TEST(MuscleEdits, InsertionShiftMovesTheDirectionOfPull) {
  for (const auto& [muscle, s] : {std::pair{"LR", 1.0}, std::pair{"MR", -1.0}}) {
    SCOPED_TRACE(muscle);
    double previous = 0;
    for (double mm : {1.0, 2.0, 3.0}) {
      const Charts h = charts_with_right_edit(muscle, "\"insertion_shift_mm\": [0, " + std::to_string(-mm) + ", 0]");
      const double d = s * deg(at(h.left_fixing, 0, 0).hd);
      EXPECT_GT(d, previous + 0.5) << mm << " mm back";
      previous = d;
    }
    const Charts up = charts_with_right_edit(muscle, R"("insertion_shift_mm": [0, 0, 2])");
    EXPECT_GT(deg(at(up.left_fixing, 0, 0).vd), 0.5);
    EXPECT_GT(deg(at(up.right_fixing, 0, 0).vd), 0.5);
    EXPECT_LT(s * deg(at(up.left_fixing, 0, 0).torsion), -0.5);
  }
}

// A displaced pulley changes the muscle's direction of action (Demer's sagging-eye / heterotopy
// findings): an LR pulley moved up gives the LR an elevating component — the right eye higher
// (right hypertropia, VD > 0 in both charts), more so in abduction where the LR pulls hardest,
// and incyclo; moved down (the sagging eye) the mirror image: hypotropia and excyclo. An MR pulley
// moved up raises the eye most in adduction. An LR pulley moved temporally (away from the globe)
// lengthens the path: a tighter LR, exo; moved nasally, eso.
TEST(MuscleEdits, PulleyShiftGivesTheMuscleANewDirectionOfAction) {
  const Charts up = charts_with_right_edit("LR", R"("pulley_shift_mm": [0, 0, 2])");
  const Charts down = charts_with_right_edit("LR", R"("pulley_shift_mm": [0, 0, -2])");
  for (const HessChart* c : {&up.left_fixing, &up.right_fixing}) {
    EXPECT_GT(deg(at(*c, 0, 0).vd), 0.5);
    EXPECT_GT(deg(at(*c, 15, 0).vd), deg(at(*c, 0, 0).vd));
  }
  EXPECT_GT(deg(at(up.left_fixing, 0, 0).torsion), 0.5);
  EXPECT_LT(deg(at(down.left_fixing, 0, 0).vd), -0.5);
  EXPECT_LT(deg(at(down.left_fixing, 0, 0).torsion), -0.5);
  // Up and down are near mirror images for a 2 mm shift (first order in the displacement).
  EXPECT_NEAR(deg(at(up.left_fixing, 0, 0).vd), -deg(at(down.left_fixing, 0, 0).vd), 0.2);

  const Charts mr_up = charts_with_right_edit("MR", R"("pulley_shift_mm": [0, 0, 2])");
  for (const HessChart* c : {&mr_up.left_fixing, &mr_up.right_fixing}) {
    EXPECT_GT(deg(at(*c, 0, 0).vd), 0.5);
    EXPECT_GT(deg(at(*c, -15, 0).vd), deg(at(*c, 0, 0).vd));
  }
  const Charts out = charts_with_right_edit("LR", R"("pulley_shift_mm": [2, 0, 0])");
  const Charts in = charts_with_right_edit("LR", R"("pulley_shift_mm": [-1, 0, 0])");
  EXPECT_LT(deg(at(out.left_fixing, 0, 0).hd), -kClinicalDeg);
  EXPECT_GT(deg(at(in.left_fixing, 0, 0).hd), 0.5);
}

// With a pulley, the origin only sets the length of the straight origin–pulley segment, never the
// direction of pull at the globe: moving the LR origin 3 mm towards its pulley is exactly a 3 mm
// longer tendon (eso), and moving it 3 mm perpendicular to that line changes the chart by less than
// a tenth as much (second order in the shift).
TEST(MuscleEdits, OriginShiftOnlyChangesTheLengthOfTheOriginPulleySegment) {
  const PatientEyes normal = build_patient_eyes(patient_with_eyes("{}"), "");
  for (const char* muscle : {"LR", "MR", "SR"}) {
    SCOPED_TRACE(muscle);
    const MuscleParameters& p = normal.right.model.muscles[*muscle_from_name(muscle)];
    const Vec3 u = (p.p_OPul - p.p_OOri).normalized();  // canonical frame: the right eye's O
    const Vec3 along = 3.0 * u;
    const Vec3 across = 3.0 * u.cross(Vec3::UnitZ().cross(u).norm() > 0.5 ? Vec3::UnitZ() : Vec3::UnitX()).normalized();
    auto vec = [](const Vec3& v) {
      return "[" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + "]";
    };
    const Charts base = charts_with_right_edit(muscle, R"("innervation_scale": 1)");
    const Charts shifted = charts_with_right_edit(muscle, "\"origin_shift_mm\": " + vec(along));
    const Charts tendon = charts_with_right_edit(muscle, R"("tendon_length_change_mm": 3)");
    const Charts sideways = charts_with_right_edit(muscle, "\"origin_shift_mm\": " + vec(across));
    EXPECT_LT(max_chart_difference_deg(shifted.left_fixing, tendon.left_fixing), 1e-4);
    EXPECT_LT(max_chart_difference_deg(shifted.right_fixing, tendon.right_fixing), 1e-4);
    const double effect = max_chart_difference_deg(shifted.left_fixing, base.left_fixing);
    EXPECT_GT(effect, kClinicalDeg);
    EXPECT_LT(max_chart_difference_deg(sideways.left_fixing, base.left_fixing), 0.1 * effect);
  }
}

// The same edits on the left eye give the mirror image of the chart (the left eye's edits are in
// its own canonical frame, x temporal): HD and torsion equal at the mirrored target, VD of
// opposite sign (its convention flips with the fixing eye).
TEST(MuscleEdits, LeftEyeEditsMirrorTheRightEyes) {
  for (const std::string& edit : {edit_block("LR", R"("innervation_scale": 0.5)"),
                                  edit_block("LR", R"("pulley_shift_mm": [0, 0, 2])"),
                                  edit_block("MR", R"("insertion_shift_mm": [0, -1, 1.5])"),
                                  edit_block("SR", R"("tendon_length_change_mm": 2)"),
                                  edit_block("SO", R"("passive_stiffness_scale": 2, "origin_shift_mm": [1, 0, 0])")}) {
    SCOPED_TRACE(edit);
    const Charts r = hess_of(patient_with_eyes(edit, "{}"));
    const Charts l = hess_of(patient_with_eyes("{}", edit));
    expect_mirrored(r, l);
  }
}

}  // namespace
}  // namespace eyesim::clinical::test
