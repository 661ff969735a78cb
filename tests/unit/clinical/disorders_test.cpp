// Disorders and surgeries of the patient file (clinical/src/patient_eyes.cpp) that had no test of
// their clinical pattern: the oculomotor (III) nerve palsy's inferior division and the complete III,
// Duane's retraction syndrome type 2, the tangential shift's sign and the advancement. Signs as in
// muscle_edits_test.cpp (SEE++: HD + eso; VD + right eye higher with the left eye fixing; torsion
// + incyclo); the left-fixing chart plots the right eye.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hess_test_support.hpp"

namespace eyesim::clinical::test {
namespace {

constexpr double kSameModelDeg = 1e-6;  // two routes to one model: see muscle_edits_test.cpp

Charts nine(const std::string& right_eye) { return hess_of(patient_with_eyes(right_eye), nine_position_targets()); }

// Inferior division of the III nerve (MR, IR and IO; the SR, from the superior division, spared):
// the eye's innervation map weakens exactly those three muscles — the same chart as palsies of the
// three — and the chart shows an exotropia worse in adduction (MR), a hypertropia worse in
// downgaze (IR) and an elevation deficit that, with the SR working, is far smaller up and out
// (the SR's field) than in a complete III palsy of the same severity.
TEST(Disorders, ThirdNerveInferiorDivisionSparesTheSuperiorRectus) {
  const std::string inferior =
      R"({"disorders": [{"type": "nerve_palsy", "nerve": "III", "division": "inferior", "severity": 0.7}]})";
  const PatientEyes eyes = build_patient_eyes(patient_with_eyes(inferior), "");
  const PatientEye& r = eyes.right;
  for (Muscle m : {Muscle::MR, Muscle::IR, Muscle::IO}) {
    EXPECT_NEAR(r.innervation.gain[m], 0.3, 1e-12) << muscle_name(m);
    EXPECT_NEAR(r.model.muscles[m].activation_cap, 0.3, 1e-12) << muscle_name(m);
  }
  for (Muscle m : {Muscle::SR, Muscle::LR, Muscle::SO}) {
    EXPECT_EQ(r.innervation.gain[m], 1.0) << muscle_name(m);
    EXPECT_EQ(r.model.muscles[m].activation_cap, r.reference.muscles[m].activation_cap) << muscle_name(m);
  }
  const Charts h = nine(inferior);
  const Charts three = nine(R"({"disorders": [{"type": "muscle_palsy", "muscle": "MR", "severity": 0.7},
      {"type": "muscle_palsy", "muscle": "IR", "severity": 0.7}, {"type": "muscle_palsy", "muscle": "IO", "severity": 0.7}]})");
  EXPECT_LT(max_chart_difference_deg(h.left_fixing, three.left_fixing), kSameModelDeg);
  EXPECT_LT(max_chart_difference_deg(h.right_fixing, three.right_fixing), kSameModelDeg);

  const HessChart& c = h.left_fixing;  // the right eye plotted, the healthy left eye fixing
  EXPECT_LT(deg(at(c, 0, 0).hd), -3.0);                              // exotropia
  EXPECT_LT(deg(at(c, -15, 0).hd), deg(at(c, 0, 0).hd) - 3.0);       // worse in adduction
  EXPECT_GT(deg(at(c, 0, 0).vd), 1.0);                               // right hypertropia (IR)
  EXPECT_GT(deg(at(c, 0, -15).vd), deg(at(c, 0, 0).vd) + 2.0);       // worse in downgaze
  const Charts complete = nine(R"({"disorders": [{"type": "nerve_palsy", "nerve": "III", "severity": 0.7}]})");
  EXPECT_LT(std::abs(deg(at(c, 15, 15).vd)), 0.5 * std::abs(deg(at(complete.left_fixing, 15, 15).vd)));
}

// Complete III palsy: the eye "down and out" — exotropia and hypotropia in primary position,
// intorted by the unopposed SO — with adduction, elevation and depression all limited; with the
// paretic eye fixing, it cannot reach the targets in the fields of its paralysed muscles.
TEST(Disorders, CompleteThirdNervePalsyIsDownAndOut) {
  const Charts h = nine(R"({"disorders": [{"type": "nerve_palsy", "nerve": "III", "severity": 1}]})");
  const HessChart& c = h.left_fixing;
  EXPECT_LT(deg(at(c, 0, 0).hd), -5.0);                          // exotropia
  EXPECT_LT(deg(at(c, 0, 0).vd), -1.5);                          // right hypotropia
  EXPECT_GT(deg(at(c, 0, 0).torsion), 1.0);                      // incyclo (SO unopposed)
  EXPECT_LT(deg(at(c, -15, 0).hd), deg(at(c, 0, 0).hd) - 5.0);   // adduction limited
  EXPECT_LT(deg(at(c, 0, 15).vd), deg(at(c, 0, 0).vd) - 5.0);    // elevation limited
  EXPECT_GT(deg(at(c, 0, -15).vd), deg(at(c, 0, 0).vd) + 5.0);   // depression limited
  for (const auto& [az, el] : {std::pair{-15.0, 0.0}, std::pair{0.0, 15.0}, std::pair{0.0, -15.0}}) {
    const HessPoint& p = at(h.right_fixing, az, el);
    EXPECT_FALSE(p.reachable) << az << "," << el;
    EXPECT_TRUE(p.converged) << az << "," << el;
    EXPECT_GT(deg(p.fixation_error), 1.0) << az << "," << el;
  }
  for (const auto& p : c.points) EXPECT_TRUE(p.reachable && p.converged);  // the healthy eye fixes anywhere
}

// Duane type 2 (the LR co-innervated by the MR command): limited adduction — an exodeviation in the
// adduction field (left gaze for the right eye), worse than in primary position — and no abduction
// deficit (aligned within 1° in right gaze, where the LR gets its own command as usual).
TEST(Disorders, DuaneTwoLimitsAdductionNotAbduction) {
  const Charts h = nine(R"({"disorders": [{"type": "duane", "duane_type": 2, "severity": 0.5}]})");
  for (const HessChart* c : {&h.left_fixing, &h.right_fixing}) {
    SCOPED_TRACE(c == &h.left_fixing ? "left fixing" : "right fixing");
    EXPECT_LT(deg(at(*c, -15, 0).hd), -3.0);
    EXPECT_LT(deg(at(*c, -15, 0).hd), deg(at(*c, 0, 0).hd) - 1.0);
    EXPECT_LT(std::abs(deg(at(*c, 15, 0).hd)), 1.0);
    EXPECT_LT(std::abs(deg(at(*c, 15, 0).vd)), 1.0);
  }
  // The co-contraction grows with the severity.
  const Charts full = nine(R"({"disorders": [{"type": "duane", "duane_type": 2, "severity": 1}]})");
  EXPECT_LT(deg(at(full.left_fixing, -15, 0).hd), deg(at(h.left_fixing, -15, 0).hd) - 3.0);
}

// Tangential shift (SEE++: + = along the insertion's circle of tangency towards intorsion): the
// insertion is moved the way an intorsion of the globe would carry it, so the muscle's pull turns
// the globe back — the eye ends extorted relative to its fellow (excyclo, torsion < 0), and a
// − shift (towards extorsion) ends incyclo. Checked for the SR and SO and the horizontal recti, on
// the torsion of the plotted right eye in primary position, for 3 mm.
TEST(Surgery, TangentialShiftTowardsIntorsionLeavesTheEyeExcyclo) {
  for (const char* m : {"SR", "SO", "IR", "LR", "MR"}) {
    SCOPED_TRACE(m);
    auto shift = [&](double mm) {
      return nine(std::string(R"({"surgeries": [{"type": "tangential_shift", "muscle": ")") + m + R"(", "mm": )" +
                  std::to_string(mm) + "}]}");
    };
    const Charts plus = shift(3), minus = shift(-3);
    const double min_torsion_deg = std::string(m) == "SO" ? 0.4 : 1.0;  // the SO's insertion is thin and posterior
    EXPECT_LT(deg(at(plus.left_fixing, 0, 0).torsion), -min_torsion_deg);
    EXPECT_GT(deg(at(minus.left_fixing, 0, 0).torsion), min_torsion_deg);
    // 1 mm does less than 3 mm, the same way.
    const Charts small = shift(1);
    EXPECT_LT(deg(at(small.left_fixing, 0, 0).torsion), 0);
    EXPECT_GT(deg(at(small.left_fixing, 0, 0).torsion), deg(at(plus.left_fixing, 0, 0).torsion));
  }
}

// Advancement (the insertion moved forwards along the muscle's arc, the opposite of a recession):
// an LR advancement tightens the LR — an exodeviation growing monotonically with the mm (about
// 2°/mm here) — and reduces the esotropia of a VI palsy. A recession and an advancement of the same
// amount cancel exactly (the insertion slides back and forth on the same great circle).
TEST(Surgery, AdvancementIsTheOppositeOfARecession) {
  auto lr = [](const std::string& surgeries) {
    return nine(R"({"surgeries": [)" + surgeries + "]}");
  };
  double previous = 0;
  for (int mm = 1; mm <= 4; ++mm) {
    const double hd = deg(at(lr(R"({"type": "advancement", "muscle": "LR", "mm": )" + std::to_string(mm) + "}").left_fixing, 0, 0).hd);
    EXPECT_LT(hd, previous - 1.0) << mm << " mm";
    previous = hd;
  }
  const double recession = deg(at(lr(R"({"type": "recession", "muscle": "LR", "mm": 2})").left_fixing, 0, 0).hd);
  EXPECT_GT(recession, 1.0);  // the opposite direction
  const Charts both = lr(R"({"type": "recession", "muscle": "LR", "mm": 3}, {"type": "advancement", "muscle": "LR", "mm": 3})");
  const Charts none = nine("{}");
  EXPECT_LT(max_chart_difference_deg(both.left_fixing, none.left_fixing), kSameModelDeg);

  const std::string vi = R"({"type": "nerve_palsy", "nerve": "VI", "severity": 0.5})";
  const double before = deg(at(nine(R"({"disorders": [)" + vi + "]}").left_fixing, 0, 0).hd);
  const double after = deg(at(nine(R"({"disorders": [)" + vi +
                                   R"(], "surgeries": [{"type": "advancement", "muscle": "LR", "mm": 2}]})")
                                  .left_fixing,
                              0, 0)
                               .hd);
  EXPECT_GT(before, 3.0);
  EXPECT_LT(after, before - 2.0);
}

}  // namespace
}  // namespace eyesim::clinical::test
