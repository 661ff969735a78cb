#pragma once
// Shared helpers for the clinical tests that read Hess–Lancaster charts: a patient written as the
// patient file's JSON (the public contract, docs/patient.schema.json), both charts of it, the point
// at a target, and the left/right mirror check.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical::test {

/// Radians to degrees, for reading deviations.
inline double deg(double rad) { return units::rad_to_deg(rad); }

/// A patient file with the given eye blocks (JSON objects, e.g. R"({"muscles": {...}})").
inline Patient patient_with_eyes(const std::string& right_eye, const std::string& left_eye = "{}",
                                 const std::string& extra_top_level = "") {
  return parse_patient_json(R"({"schema": "eyesim.patient/1", "id": "t", )" + extra_top_level + R"("eyes": {"right": )" +
                            right_eye + R"(, "left": )" + left_eye + "}}");
}

/// The two charts of a patient. Left fixing plots the right eye (the primary deviation of a
/// right-eye disorder); right fixing plots the left eye (the secondary deviation).
struct Charts {
  HessChart right_fixing, left_fixing;
};

inline Charts hess_of(const Patient& p, const std::vector<HessTarget>& targets = default_hess_targets()) {
  const auto charts = compute_hess(build_patient_eyes(p, ""), targets);
  return {charts.at(0), charts.at(1)};
}

/// The point of `chart` at target (az, el) [deg]; throws if the chart has none there.
inline const HessPoint& at(const HessChart& c, double az_deg, double el_deg) {
  for (const auto& p : c.points)
    if (std::abs(deg(p.target.az) - az_deg) < 1e-9 && std::abs(deg(p.target.el) - el_deg) < 1e-9) return p;
  throw std::runtime_error("no Hess point at (" + std::to_string(az_deg) + ", " + std::to_string(el_deg) + ")");
}

/// Largest |difference| of HD, VD and torsion between two charts with the same targets [deg].
inline double max_chart_difference_deg(const HessChart& a, const HessChart& b) {
  double d = 0;
  for (size_t i = 0; i < a.points.size(); ++i) {
    d = std::max({d, std::abs(deg(a.points[i].hd - b.points[i].hd)), std::abs(deg(a.points[i].vd - b.points[i].vd)),
                  std::abs(deg(a.points[i].torsion - b.points[i].torsion))});
  }
  return d;
}

/// A right-eye patient `r` and its mirror `l` (the same edits on the left eye) give mirrored
/// charts: r's right-fixing chart at (az, el) equals l's left-fixing chart at (−az, el), and r's
/// left-fixing chart equals l's right-fixing one — HD and torsion equal, VD of opposite sign
/// (SEE++: VD + = left eye lower with the right eye fixing, right eye higher with the left fixing).
/// Step (A) stops at 1e-6 rad of fixation error (5.7e-5°), so reachable points agree to 1e-4°;
/// unreachable ones end where their search stalls and agree to the chart's 0.01° resolution.
inline void expect_mirrored(const Charts& r, const Charts& l) {
  for (const auto& [rc, lc] : {std::pair{&r.right_fixing, &l.left_fixing}, std::pair{&r.left_fixing, &l.right_fixing}}) {
    for (const auto& p : rc->points) {
      SCOPED_TRACE(testing::Message() << "target " << deg(p.target.az) << "," << deg(p.target.el));
      const HessPoint& q = at(*lc, -deg(p.target.az), deg(p.target.el));
      ASSERT_EQ(p.reachable, q.reachable);
      ASSERT_TRUE(p.converged && q.converged);
      const double tol = p.reachable ? 1e-4 : 1e-2;
      EXPECT_NEAR(deg(p.hd), deg(q.hd), tol);
      EXPECT_NEAR(deg(p.vd), -deg(q.vd), tol);
      EXPECT_NEAR(deg(p.torsion), deg(q.torsion), tol);
    }
  }
}

}  // namespace eyesim::clinical::test
