// The clinic's edits pass through the model's one gate (finalize_eye_model): an edit that breaks an
// invariant is refused at its patient-file path, and the Faden works at clinical amounts.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

Patient patient_with_right(const std::string& right_eye_json) {
  return parse_patient_json(R"({"schema":"eyesim.patient/1","id":"t","eyes":{"right":)" + right_eye_json + "}}");
}

// The InputError of building the eyes, or "" if they build.
std::string build_error(const Patient& p) {
  try {
    build_patient_eyes(p, "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The issue's example: the LR pulley moved 5 mm nasally and 5 mm forward lands inside the globe.
// Before the gate, `hess` charted it and `export osim` wrote a model eyesim's own importer refused.
TEST(ModelGate, PulleyShiftIntoTheGlobeIsRefusedAtItsField) {
  const std::string e = build_error(patient_with_right(R"({"muscles":{"LR":{"pulley_shift_mm":[-5,5,0]}}})"));
  EXPECT_EQ(e.rfind("/eyes/right/muscles/LR/pulley_shift_mm: ", 0), 0u) << e;
  EXPECT_NE(e.find("LR pulley lies inside the globe"), std::string::npos) << e;
  EXPECT_NE(e.find("radius 12 mm"), std::string::npos) << e;
  // The mirror image on the left eye is refused the same way, at the left eye's path.
  const Patient left = parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"t","eyes":{"left":{"muscles":{"LR":{"pulley_shift_mm":[-5,5,0]}}}}})");
  EXPECT_EQ(build_error(left).rfind("/eyes/left/muscles/LR/pulley_shift_mm: ", 0), 0u) << build_error(left);
}

TEST(ModelGate, TendonShorterThanNothingIsRefused) {
  // The IO's tendon is 1.33 mm: -3 mm used to be clamped silently to 0 (the same model as -2 mm).
  const std::string e = build_error(patient_with_right(R"({"muscles":{"IO":{"tendon_length_change_mm":-3}}})"));
  EXPECT_EQ(e.rfind("/eyes/right/muscles/IO/tendon_length_change_mm: ", 0), 0u) << e;
  EXPECT_NE(e.find("tendon slack length is negative"), std::string::npos) << e;
  EXPECT_EQ(build_error(patient_with_right(R"({"muscles":{"IO":{"tendon_length_change_mm":-1}}})")), "");
}

TEST(ModelGate, ADisorderThatBreaksTheModelIsNamed) {
  // A pulley displacement of 5 mm (the largest allowed) straight towards the centre.
  const std::string e = build_error(patient_with_right(
      R"({"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":0.5},
                      {"type":"pulley_displacement","muscle":"MR","dx_mm":5,"dy_mm":0,"dz_mm":0}]})"));
  EXPECT_EQ(e.rfind("/eyes/right/disorders/1: ", 0), 0u) << e;
}

// Every example patient and every scenario builds (the gate refuses nothing clinical).
TEST(ModelGate, EveryExamplePatientAndScenarioBuilds) {
  for (const std::string& id : builtin_patient_ids()) {
    const Patient p = load_patient(id);
    EXPECT_NO_THROW(build_patient_eyes(p, "")) << id;
    for (const auto& [name, scenario] : p.scenarios) EXPECT_NO_THROW(build_patient_eyes(p, name)) << id << " " << name;
  }
}

// --- Faden (posterior fixation) at clinical amounts: MR 10-14 mm, LR 12-16 mm -------------------

struct FadenCase {
  Muscle muscle;
  double mm;
};

PatientEyes faden_eyes(Muscle m, double mm) {
  char buf[200];
  std::snprintf(buf, sizeof buf, R"({"surgeries":[{"type":"faden","muscle":"%s","mm":%g}]})",
                std::string(muscle_name(m)).c_str(), mm);
  return build_patient_eyes(patient_with_right(buf), "");
}

// The largest horizontal rotation [deg] into `m`'s field that the right eye reaches when it fixes
// (1-degree steps): its duction limit under the clinic's innervation law.
double duction_limit_deg(const PatientEyes& eyes, Muscle m) {
  const double sign = m == Muscle::MR ? -1 : 1;  // right eye adducts towards the patient's left
  double reached = 0;
  for (double a = 1; a <= 50; a += 1) {
    const auto c = compute_hess(eyes, {{"h", {units::deg_to_rad(sign * a), 0}}}, {Side::Right});
    if (!c[0].points[0].reachable || !c[0].points[0].converged) break;
    reached = a;
  }
  return reached;
}

class Faden : public ::testing::TestWithParam<FadenCase> {};

TEST_P(Faden, LimitsItsFieldAndKeepsPrimaryPosition) {
  const FadenCase c = GetParam();
  const PatientEyes eyes = faden_eyes(c.muscle, c.mm);
  const MuscleParameters& op = eyes.right.model.muscles[c.muscle];
  const MuscleParameters& ref = eyes.right.reference.muscles[c.muscle];
  // Physical lengths (the old Faden left MR's slack at -7.1 mm for 12 mm): no negative tendon,
  // fibres shorter (the sutured part is no longer free), the insertion on the sclera behind the old one.
  EXPECT_GE(op.tendon_slack_length, 0);
  EXPECT_GT(op.optimal_fiber_length, 0.5 * ref.optimal_fiber_length);
  EXPECT_LE(op.optimal_fiber_length, ref.optimal_fiber_length);
  EXPECT_NEAR(op.p_EIns.norm(), eyes.right.model.globe_radius, 1e-12);
  EXPECT_LT(op.p_EIns.y(), ref.p_EIns.y() - 1e-3) << "the effective insertion moved back";
  // Primary position changes by less than 3 prism dioptres with either eye fixing.
  const auto primary = compute_hess(eyes, {{"c", {0, 0}}});
  for (const auto& chart : primary) {
    ASSERT_TRUE(chart.points[0].converged);
    EXPECT_LT(std::abs(units::rad_to_pd(chart.points[0].hd)), 3.0) << side_name(chart.fixing);
    EXPECT_LT(std::abs(units::rad_to_pd(chart.points[0].vd)), 3.0) << side_name(chart.fixing);
  }
  // The duction into the muscle's field is limited, well short of the healthy eye's.
  PatientEyes healthy = eyes;
  healthy.right.model = healthy.right.reference;
  const double limit = duction_limit_deg(eyes, c.muscle), normal = duction_limit_deg(healthy, c.muscle);
  EXPECT_GE(normal, 45);
  EXPECT_LE(limit, normal - 10) << "limit " << limit << " deg, healthy " << normal << " deg";
  EXPECT_GE(limit, 15) << "a Faden limits, it does not paralyse";
  // Incomitance: with the operated eye fixing at 30 deg in the field, the other eye over-rotates
  // (secondary deviation away from the muscle's action: exo for the MR, eso for the LR).
  const double sign = c.muscle == Muscle::MR ? -1 : 1;
  const auto field = compute_hess(eyes, {{"f", {units::deg_to_rad(sign * 25), 0}}}, {Side::Right});
  const double hd_pd = units::rad_to_pd(field[0].points[0].hd);
  if (c.muscle == Muscle::MR) EXPECT_LT(hd_pd, -5); else EXPECT_GT(hd_pd, 5);
}

INSTANTIATE_TEST_SUITE_P(ClinicalAmounts, Faden,
                         ::testing::Values(FadenCase{Muscle::MR, 10}, FadenCase{Muscle::MR, 12},
                                           FadenCase{Muscle::MR, 14}, FadenCase{Muscle::LR, 12},
                                           FadenCase{Muscle::LR, 14}, FadenCase{Muscle::LR, 16}),
                         [](const auto& info) {
                           return std::string(muscle_name(info.param.muscle)) + "_" +
                                  std::to_string(static_cast<int>(info.param.mm)) + "mm";
                         });

}  // namespace
}  // namespace eyesim::clinical
