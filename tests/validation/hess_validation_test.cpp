// Hess–Lancaster charts (clinical/src/hess.cpp) show the clinical patterns: a normal patient is
// orthophoric, each palsy of the OpenEyeSim paper's Fig. 7 gives the deviation the paper (and the
// clinic) describe, secondary deviation exceeds primary, surgery moves the chart the right way.
#include "eyesim/clinical/clinical_words.hpp"
#include "eyesim/clinical/hess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eyesim/clinical/validation.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

const HessPoint& at(const HessChart& c, double az, double el) {
  for (const auto& p : c.points)
    if (std::abs(rad_to_deg(p.target.az) - az) < 1e-9 && std::abs(rad_to_deg(p.target.el) - el) < 1e-9) return p;
  throw std::runtime_error("no such target");
}

struct Charts {
  HessChart right_fixing, left_fixing;
};
Charts hess_of(const Patient& p, const std::string& scenario = "") {
  const auto charts = compute_hess(build_patient_eyes(p, scenario), default_hess_targets());
  return {charts[0], charts[1]};
}
Charts hess_of(const std::string& id, const std::string& scenario = "") { return hess_of(load_patient(id), scenario); }

double deg(double rad) { return rad_to_deg(rad); }

// A normal patient: every deviation below 0.5° in both charts, every target reached.
TEST(Hess, NormalPatientIsOrthophoric) {
  const Charts h = hess_of("normal");
  for (const HessChart* c : {&h.right_fixing, &h.left_fixing}) {
    ASSERT_EQ(c->points.size(), 17u);
    for (const auto& p : c->points) {
      EXPECT_TRUE(p.converged && p.reachable);
      EXPECT_LT(std::abs(deg(p.hd)), 0.5);
      EXPECT_LT(std::abs(deg(p.vd)), 0.5);
      EXPECT_LT(std::abs(deg(p.torsion)), 0.5);
    }
  }
}

// A right palsy and the same left palsy give mirrored charts: the right-fixing chart of one at
// (az, el) equals the left-fixing chart of the other at (−az, el) — HD and torsion equal, VD of
// opposite sign (its convention flips with the fixing eye).
TEST(Hess, LeftAndRightPalsiesMirror) {
  Patient right = load_patient("r-vi-palsy");
  Patient left = right;
  std::swap(left.right, left.left);
  const Charts r = hess_of(right), l = hess_of(left);
  // Step (A) stops at 1e-6 rad (5.7e-5°) of fixation error; a target the paretic eye cannot
  // reach ends wherever its search stalls, so it mirrors only to the chart's 0.01° resolution.
  for (const auto& p : r.right_fixing.points) {
    const HessPoint& q = at(l.left_fixing, -deg(p.target.az), deg(p.target.el));
    ASSERT_EQ(p.reachable, q.reachable);
    const double tol = p.reachable ? 1e-4 : 1e-2;
    EXPECT_NEAR(deg(p.hd), deg(q.hd), tol);
    EXPECT_NEAR(deg(p.vd), -deg(q.vd), tol);
    EXPECT_NEAR(deg(p.torsion), deg(q.torsion), tol);
  }
}

// Abducens palsy (seed Fig. 7B, right LR −50 %): esotropia in primary position, larger in the
// field of the paretic LR (right gaze), essentially no vertical deviation; secondary deviation
// (paretic right eye fixing) larger than primary.
TEST(Hess, AbducensPalsyPattern) {
  const Charts h = hess_of("r-vi-palsy");
  const double primary = deg(at(h.left_fixing, 0, 0).hd), secondary = deg(at(h.right_fixing, 0, 0).hd);
  EXPECT_GT(primary, 2.0);
  EXPECT_GT(secondary, primary);
  for (const HessChart* c : {&h.right_fixing, &h.left_fixing}) {
    EXPECT_GT(deg(at(*c, 15, 0).hd), deg(at(*c, 0, 0).hd));
    EXPECT_GT(deg(at(*c, 0, 0).hd), deg(at(*c, -15, 0).hd));
    EXPECT_GT(deg(at(*c, 30, 0).hd), deg(at(*c, 0, 0).hd));
    for (const auto& p : c->points)
      if (p.field == "inner") EXPECT_LT(std::abs(deg(p.vd)), 1.0) << deg(p.target.az) << "," << deg(p.target.el);
  }
}

// Isolated MR palsy (seed Fig. 7A, right MR −40 %): exodeviation, the right eye's deficit is in
// adduction (left gaze), secondary larger than primary.
TEST(Hess, MedialRectusPalsyPattern) {
  const Charts h = hess_of("r-mr-palsy");
  EXPECT_LT(deg(at(h.left_fixing, 0, 0).hd), -2.0);
  EXPECT_LT(deg(at(h.right_fixing, 0, 0).hd), deg(at(h.left_fixing, 0, 0).hd));
  for (const HessChart* c : {&h.right_fixing, &h.left_fixing})
    EXPECT_LT(deg(at(*c, -15, 0).hd), deg(at(*c, 15, 0).hd));  // more exo where the right eye adducts
}

// SR palsy (seed Fig. 7C, right SR −25 %): the right eye lower, worst in elevation.
TEST(Hess, SuperiorRectusPalsyPattern) {
  const Charts h = hess_of("r-sr-palsy");
  // Right fixing: VD + = left eye lower, so a low right eye (left relatively higher) is negative;
  // left fixing: VD + = right eye higher, so negative again.
  for (const HessChart* c : {&h.right_fixing, &h.left_fixing}) {
    EXPECT_LT(deg(at(*c, 0, 0).vd), -0.5);
    EXPECT_LT(deg(at(*c, 0, 15).vd), deg(at(*c, 0, -15).vd));
    EXPECT_LT(deg(at(*c, 15, 15).vd), deg(at(*c, 15, -15).vd));
  }
}

// Duane III as the seed models it (right LR and MR −40 %): limited abduction (eso in right gaze)
// and limited adduction (exo in left gaze).
TEST(Hess, DuaneThreePattern) {
  const Charts h = hess_of("r-duane-iii-seed");
  for (const HessChart* c : {&h.right_fixing, &h.left_fixing}) {
    EXPECT_GT(deg(at(*c, 15, 0).hd), 2.0);
    EXPECT_LT(deg(at(*c, -15, 0).hd), -2.0);
  }
}

// The other examples: each moves the chart in its documented direction.
TEST(Hess, OtherDisordersMoveTheChartTheDocumentedWay) {
  {  // left IV palsy: left hypertropia (R fixing: VD + = left lower, so negative), worse in downgaze,
     // left eye excyclo (R fixing plots the left eye: torsion < 0)
    const Charts h = hess_of("l-iv-palsy");
    EXPECT_LT(deg(at(h.right_fixing, 0, 0).vd), -0.5);
    EXPECT_LT(deg(at(h.right_fixing, 0, -15).vd), deg(at(h.right_fixing, 0, 15).vd));
    EXPECT_LT(deg(at(h.right_fixing, 0, 0).torsion), -0.3);
  }
  {  // INO: straight ahead aligned, exo in left gaze (the right eye cannot adduct)
    const Charts h = hess_of("r-ino");
    EXPECT_LT(std::abs(deg(at(h.left_fixing, 0, 0).hd)), 0.5);
    EXPECT_LT(deg(at(h.left_fixing, -15, 0).hd), -2.0);
  }
  {  // Duane I: limited abduction of the right eye
    const Charts h = hess_of("r-duane-i");
    EXPECT_GT(deg(at(h.left_fixing, 15, 0).hd), deg(at(h.left_fixing, -15, 0).hd) + 3.0);
  }
  {  // III superior division, IR restriction, Brown: the right eye lower, most in upgaze
    for (const char* id : {"r-iii-superior", "r-ir-restriction", "r-brown"}) {
      const Charts h = hess_of(id);
      EXPECT_LT(deg(at(h.left_fixing, 0, 15).vd), -1.0) << id;
      EXPECT_LT(deg(at(h.left_fixing, 0, 15).vd), deg(at(h.left_fixing, 0, -15).vd)) << id;
    }
    // Brown: the elevation deficit is worse in adduction (up-left for the right eye).
    const Charts b = hess_of("r-brown");
    EXPECT_LT(deg(at(b.left_fixing, -15, 15).vd), deg(at(b.left_fixing, 15, 15).vd));
  }
  {  // sagging eye: a small vertical deviation, right eye lower, and excyclo of the right eye
    const Charts h = hess_of("sagging-eye");
    EXPECT_LT(deg(at(h.left_fixing, 0, 0).vd), -0.3);
    EXPECT_LT(deg(at(h.left_fixing, 0, 0).torsion), -0.3);
    EXPECT_LT(std::abs(deg(at(h.left_fixing, 0, 0).vd)), 3.0);
  }
}

// Zero amounts change nothing: every disorder at severity 0 and every surgery at 0 mm leaves the
// normal chart as it is.
TEST(Hess, ZeroAmountChangesNothing) {
  const Charts normal = hess_of("normal");
  const Patient p = parse_patient_json(R"({"schema":"eyesim.patient/1","id":"zero","eyes":{"right":{
    "disorders":[{"type":"muscle_palsy","muscle":"SR","severity":0},{"type":"nerve_palsy","nerve":"III","severity":0},
                 {"type":"ino","severity":0},{"type":"duane","duane_type":3,"severity":0},
                 {"type":"restriction","muscle":"IR","severity":0},{"type":"brown","severity":0},
                 {"type":"pulley_displacement","muscle":"LR","dx_mm":0,"dy_mm":0,"dz_mm":0}],
    "surgeries":[{"type":"recession","muscle":"MR","mm":0},{"type":"resection","muscle":"LR","mm":0},
                 {"type":"plication","muscle":"SR","mm":0},{"type":"tangential_shift","muscle":"IR","mm":0},
                 {"type":"faden","muscle":"MR","mm":0},{"type":"advancement","muscle":"LR","mm":0}]}}})");
  const Charts z = hess_of(p);
  for (size_t i = 0; i < normal.right_fixing.points.size(); ++i) {
    EXPECT_NEAR(z.right_fixing.points[i].hd, normal.right_fixing.points[i].hd, 1e-12);
    EXPECT_NEAR(z.left_fixing.points[i].vd, normal.left_fixing.points[i].vd, 1e-12);
  }
}

// Surgery for the example esotropia: an MR recession and an LR resection each reduce the
// esotropia, monotonically in mm; the post-op plan is closer to ortho than pre-op.
TEST(Hess, SurgeryReducesTheEsotropiaMonotonically) {
  const Patient base = load_patient("r-esotropia-plan");
  auto primary_hd = [&](const std::vector<Surgery>& s) {
    Patient p = base;
    p.right.surgeries.insert(p.right.surgeries.end(), s.begin(), s.end());
    const auto charts = compute_hess(build_patient_eyes(p, ""), nine_position_targets(), {Side::Left});
    return deg(at(charts[0], 0, 0).hd);
  };
  const double pre = primary_hd({});
  EXPECT_GT(pre, 5.0);
  for (const SurgeryType type : {SurgeryType::Recession, SurgeryType::Resection}) {
    const Muscle m = type == SurgeryType::Recession ? Muscle::MR : Muscle::LR;
    double prev = pre;
    for (double mm = 0.5; mm <= 3.0 + 1e-9; mm += 0.5) {
      const double hd = primary_hd({Surgery{type, m, mm, {}}});
      EXPECT_LT(hd, prev) << surgery_type_name(type) << " " << mm << " mm";
      prev = hd;
    }
  }
  const Charts pre_c = hess_of(base), post_c = hess_of(base, "post-op");
  auto rms = [](const HessChart& c) {
    double s = 0;
    int n = 0;
    for (const auto& p : c.points)
      if (p.field == "inner") s += p.hd * p.hd + p.vd * p.vd, ++n;
    return std::sqrt(s / n);
  };
  EXPECT_LT(rms(post_c.left_fixing), rms(pre_c.left_fixing));
  EXPECT_LT(rms(post_c.right_fixing), rms(pre_c.right_fixing));
}

// A Hummelsheim transposition for a complete VI palsy reduces the esotropia; a Faden on the MR
// weakens it more in its field (adduction) than in primary position.
TEST(Hess, TranspositionAndFaden) {
  const Patient vi = parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"vi","eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":0.9}]}}})");
  Patient hum = vi;
  hum.right.surgeries.push_back(Surgery{SurgeryType::Transposition, std::nullopt, 0, Transposition::Hummelsheim});
  const double before = deg(at(hess_of(vi).left_fixing, 0, 0).hd), after = deg(at(hess_of(hum).left_fixing, 0, 0).hd);
  EXPECT_LT(after, before);
  const Patient eso = load_patient("r-esotropia-plan");
  Patient faden = eso;
  faden.right.surgeries.push_back(Surgery{SurgeryType::Faden, Muscle::MR, 12, {}});
  const Charts a = hess_of(eso), b = hess_of(faden);
  const double change_primary = deg(at(a.left_fixing, 0, 0).hd - at(b.left_fixing, 0, 0).hd);
  const double change_adduction = deg(at(a.left_fixing, -15, 0).hd - at(b.left_fixing, -15, 0).hd);
  EXPECT_GT(change_adduction, change_primary);
}

// The other procedures move the chart the documented way: Jensen and plication reduce an
// esotropia like Hummelsheim and resection; Knapp (MR and LR moved up) raises a right eye with a
// double-elevator palsy (SR and IO weak).
TEST(Hess, JensenPlicationKnapp) {
  const Patient vi = parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"vi","eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":0.9}]}}})");
  const double before = deg(at(hess_of(vi).left_fixing, 0, 0).hd);
  for (const Surgery& s : {Surgery{SurgeryType::Transposition, std::nullopt, 0, Transposition::Jensen}, Surgery{SurgeryType::Plication, Muscle::LR, 2, {}}}) {
    Patient p = vi;
    p.right.surgeries.push_back(s);
    EXPECT_LT(deg(at(hess_of(p).left_fixing, 0, 0).hd), before) << describe_surgery(s);
  }
  const Patient de = parse_patient_json(R"({"schema":"eyesim.patient/1","id":"de","eyes":{"right":{"disorders":[
      {"type":"muscle_palsy","muscle":"SR","severity":0.8},{"type":"muscle_palsy","muscle":"IO","severity":0.8}]}}})");
  Patient knapp = de;
  knapp.right.surgeries.push_back(Surgery{SurgeryType::Transposition, std::nullopt, 0, Transposition::Knapp});
  const double vd_before = deg(at(hess_of(de).left_fixing, 0, 15).vd), vd_after = deg(at(hess_of(knapp).left_fixing, 0, 15).vd);
  EXPECT_LT(vd_before, -1.0);      // the right eye is low in upgaze (left fixing: VD + = right higher)
  EXPECT_GT(vd_after, vd_before);  // Knapp raises it
}

// 1,000 random valid patients (parameters within clinical ranges): no NaN anywhere, and every
// point that did not converge is flagged as such.
TEST(Hess, RandomPatientsNeverProduceNaN) {
  std::mt19937 rng(123);
  std::uniform_real_distribution<double> sev(0, 1), mm(0, 6);
  const SurgeryType surgeries[] = {SurgeryType::Recession, SurgeryType::Resection, SurgeryType::Plication,
                                   SurgeryType::TangentialShift};
  int flagged = 0, points = 0;
  for (int i = 0; i < 1000; ++i) {
    Patient p;
    p.id = "random";
    for (EyeSpec* e : {&p.right, &p.left}) {
      const int nd = static_cast<int>(rng() % 3);
      for (int k = 0; k < nd; ++k) {
        Disorder d;
        d.type = static_cast<DisorderType>(rng() % 7);  // every disorder type
        d.severity = sev(rng);
        d.muscle = kAllMuscles[rng() % 6];
        d.nerve = static_cast<Nerve>(rng() % 3);
        d.duane_type = 1 + static_cast<int>(rng() % 3);
        d.displacement_mm = Vec3(2 * sev(rng) - 1, 2 * sev(rng) - 1, 2 * sev(rng) - 1) * 2;
        e->disorders.push_back(d);
      }
      if (rng() % 3 == 0) e->surgeries.push_back(Surgery{surgeries[rng() % 4], kAllMuscles[rng() % 6], mm(rng), {}});
    }
    const auto charts = compute_hess(build_patient_eyes(p, ""), nine_position_targets());
    for (const auto& c : charts)
      for (const auto& pt : c.points) {
        ++points;
        if (!pt.converged) {
          ++flagged;
          EXPECT_FALSE(pt.message.empty());
          continue;
        }
        ASSERT_TRUE(std::isfinite(pt.hd) && std::isfinite(pt.vd) && std::isfinite(pt.torsion) &&
                    std::isfinite(pt.following_eye.gaze.az) && std::isfinite(pt.fixation_error))
            << "patient " << i;
      }
  }
  std::printf("random patients: %d points, %d flagged as not converged\n", points, flagged);
}

// The clinical rows of `eyesim validate`: every check passes; a known limitation still disagrees
// and says why.
TEST(Hess, ClinicalValidationRows) {
  const auto rows = run_clinical_validation();
  ASSERT_GE(rows.size(), 5u);
  for (const auto& r : rows) {
    SCOPED_TRACE(r.id);
    EXPECT_TRUE(std::isfinite(r.ours));
    if (r.limitation) {
      EXPECT_FALSE(r.pass);
      EXPECT_FALSE(r.note.empty());
    } else {
      EXPECT_TRUE(r.pass) << r.ours << " vs " << r.reference;
    }
  }
}

}  // namespace
}  // namespace eyesim::clinical
