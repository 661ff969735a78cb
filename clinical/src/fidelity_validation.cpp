// The clinical-fidelity rows of `eyesim validate` (issue 15; docs/validation.md §Clinical
// fidelity): palsies of clinical size and shape, chronic palsies, the head-tilt test,
// dose–response on a comitant esotropia and transpositions for a chronic complete VI palsy. Each
// band is the published range or mean ± 1 SD; nothing in the model was tuned to them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "eyesim/clinical/fidelity_validation.hpp"
#include "eyesim/clinical/hess.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::deg_to_rad;
using units::rad_to_pd;

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// A band row [lo, hi] with words for its misses.
ValidationRow band(const std::string& id, const std::string& quantity, const std::string& unit, double ours, double lo,
                   double hi, const std::string& source, const char* above = "too large", const char* below = "too small") {
  ValidationRow r = make_validation_row(id, quantity, unit, ours, (lo + hi) / 2, (hi - lo) / 2, source,
                                        "band " + fmt(lo) + " to " + fmt(hi) + " " + unit);
  r.above_word = above;
  r.below_word = below;
  return r;
}

// `model` empty: the patient's own model; else the patient is put on it (run_fidelity_validation).
Patient on_model(Patient p, const std::string& model) {
  if (!model.empty()) p.model = model;
  return p;
}

Patient patient_from(const std::string& eyes_json, const std::string& model) {
  return on_model(parse_patient_json(R"({"schema":"eyesim.patient/1","id":"validation","eyes":)" + eyes_json + "}"), model);
}

Patient example(const std::string& id, const std::string& model) { return on_model(load_patient(id), model); }

// One chart point [PD or deg per the accessor]: the deviation at (az, el) [deg] with `fixing` fixing.
HessPoint point(const PatientEyes& eyes, Side fixing, double az, double el, double tilt_deg = 0) {
  HessOptions o;
  o.head_tilt = deg_to_rad(tilt_deg);
  HessPoint p = compute_hess(eyes, {HessTarget{"v", {deg_to_rad(az), deg_to_rad(el)}}}, {fixing}, o)[0].points[0];
  // A point whose solves did not converge holds no deviation: NaN, so that its row FAILs ("not a
  // finite number") instead of reading the flagged point's zeros as orthophoria.
  if (!p.converged) p.hd = p.vd = p.torsion = p.fixing_eye.torsion = std::numeric_limits<double>::quiet_NaN();
  return p;
}

// max that keeps a NaN (a non-converged point) instead of dropping it as std::max may.
double max_or_nan(double a, double b) { return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::max(a, b); }

// Horizontal deviation [PD, + eso] of the palsied right eye, the left eye fixing.
double et_pd(const PatientEyes& e, double az, double el) { return rad_to_pd(point(e, Side::Left, az, el).hd); }

void vi_palsy_rows(std::vector<ValidationRow>& rows, double severity, const std::string& tag, const std::string& model) {
  const PatientEyes e = build_patient_eyes(
      patient_from(R"({"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":)" + std::to_string(severity) + "}]}}", model), "");
  const double primary = et_pd(e, 0, 0), up = et_pd(e, 0, 30), down = et_pd(e, 0, -30), right = et_pd(e, 30, 0);
  const std::string what = tag + " VI palsy";
  rows.push_back(band("hess." + tag + "_vi.vertical_incomitance", what + ": largest |ET(30 deg up or down) - ET(primary)|",
                      "PD", max_or_nan(std::abs(up - primary), std::abs(down - primary)), 0, 15,
                      "clinical VI palsies: no large A/V pattern (> 10 PD A, > 15 PD V is significant)"));
  rows.push_back(make_lower_bound_row("hess." + tag + "_vi.worst_ipsilateral",
                                      what + ": ET in 30 deg right gaze minus the larger of 30 deg up/down", "PD",
                                      right - max_or_nan(up, down), 0, "a VI palsy is worst in ipsilateral gaze",
                                      "check: > 0"));
  // Pihlblad & Demer 2014 (J AAPOS 18:235-240; 79 unilateral isolated abducens palsies): of the
  // cases with a hypertropia, the greatest hypertropia in lateral or central gaze was 5.0 +- 2.3 PD
  // (range 1-8) on routine examination (alternate cover, Krimsky) and 5.8 +- 4.2 PD (range 2-24) on
  // Hess screen testing, whose oblique positions the routine figure does not include. So two rows:
  // the chart's central and lateral targets (elevation 0) against the first, the whole chart against
  // the second; either eye fixing. A point that did not converge is NaN and fails its row.
  double vd_lateral = 0, vd_chart = 0;
  for (const HessTarget& t : default_hess_targets())
    for (Side f : {Side::Left, Side::Right}) {
      const HessPoint p = point(e, f, units::rad_to_deg(t.target.az), units::rad_to_deg(t.target.el));
      const double v = std::abs(rad_to_pd(p.vd));
      vd_chart = max_or_nan(vd_chart, v);
      if (t.target.el == 0) vd_lateral = max_or_nan(vd_lateral, v);
    }
  rows.push_back(band("hess." + tag + "_vi.hypertropia", what + ": largest vertical deviation in central and lateral gaze",
                      "PD", vd_lateral, 0, 8,
                      "Pihlblad 2014: greatest HT in lateral or central gaze 5.0 +- 2.3 PD, range 1-8 (band 0-8 PD)"));
  rows.push_back(band("hess." + tag + "_vi.hypertropia_chart", what + ": largest vertical deviation over the whole chart",
                      "PD", vd_chart, 0, 24,
                      "Pihlblad 2014: greatest HT on Hess screen testing 5.8 +- 4.2 PD, range 2-24 (band 0-24 PD)"));
}

}  // namespace

std::vector<ValidationRow> run_fidelity_validation(const std::string& model) {
  std::vector<ValidationRow> rows;
  vi_palsy_rows(rows, 0.5, "half", model);
  vi_palsy_rows(rows, 1.0, "complete", model);
  // Chronic complete palsies, the sound eye fixing.
  {
    const PatientEyes vi = build_patient_eyes(example("r-vi-chronic", model), "");
    rows.push_back(band("hess.chronic_vi.primary_et", "chronic complete VI palsy: primary ET, sound eye fixing", "PD",
                        et_pd(vi, 0, 0), 30, 80, "chronic complete VI palsies before surgery: 30-80 PD (Foster 1997; Simons 2000: 36.7 +- 12.7)"));
    const PatientEyes iii = build_patient_eyes(
        patient_from(R"({"right":{"disorders":[{"type":"nerve_palsy","nerve":"III","severity":1,"onset":"chronic"}]}})", model), "");
    const HessPoint p = point(iii, Side::Left, 0, 0);
    rows.push_back(band("hess.chronic_iii.primary_xt", "chronic complete III palsy: primary XT, sound eye fixing", "PD",
                        -rad_to_pd(p.hd), 55, 85, "complete III palsy: XT median 67.5 PD, IQR 57.5-70"));
    // Left eye fixing: VD + = right eye higher; a hypotropia is negative.
    rows.push_back(band("hess.chronic_iii.hypotropia", "chronic complete III palsy: primary hypotropia", "PD",
                        -rad_to_pd(p.vd), 8, 20, "complete III palsy: hypotropia median 13.5 PD, IQR 10-20"));
  }
  // Complete acquired SO palsy (left), the right eye fixing: VD + = left eye lower, so LHT = -VD.
  {
    const PatientEyes acute = build_patient_eyes(
        patient_from(R"({"left":{"disorders":[{"type":"nerve_palsy","nerve":"IV","severity":1}]}})", model), "");
    const PatientEyes chronic = build_patient_eyes(example("l-iv-chronic", model), "");
    auto lht = [](const PatientEyes& e, double az, double el, double tilt = 0) {
      return -rad_to_pd(point(e, Side::Right, az, el, tilt).vd);
    };
    rows.push_back(band("hess.so.primary_ht", "complete SO palsy: primary HT", "PD", lht(acute, 0, 0), 2, 16,
                        "Hata 2013: 5.7 +- 3.3 PD (microvascular); band 2-16 PD"));
    double others = -1e9;
    for (double az : {-15.0, 0.0, 15.0})
      for (double el : {-15.0, 0.0, 15.0})
        if (!(az == 15 && el == -15)) others = max_or_nan(others, lht(acute, az, el));
    rows.push_back(make_lower_bound_row("hess.so.max_contralateral_down",
                                        "acute SO palsy: HT in contralateral downgaze minus the largest elsewhere (inner field)",
                                        "PD", lht(acute, 15, -15) - others, 0,
                                        "clinical: largest in the field of the SO (down and in)", "check: > 0"));
    // Torsion of the plotted (paretic) eye, + = incyclo: excyclo is negative.
    const double ex_down = -units::rad_to_deg(point(acute, Side::Right, 0, -30).torsion);
    const double ex_primary = -units::rad_to_deg(point(acute, Side::Right, 0, 0).torsion);
    rows.push_back(band("hess.so.excyclo_down", "complete SO palsy: excyclotorsion of the paretic eye in 30 deg downgaze",
                        "deg", ex_down, 5, 15, "clinical: 5-15 deg in downgaze"));
    rows.push_back(band("hess.so.excyclo_primary", "complete SO palsy: excyclotorsion in primary position", "deg",
                        ex_primary, 0, 10, "clinical: < 10 deg in primary position"));
    // V pattern: HD (eso +) in 30 deg downgaze minus in 30 deg upgaze.
    const double v = rad_to_pd(point(acute, Side::Right, 0, -30).hd) - rad_to_pd(point(acute, Side::Right, 0, 30).hd);
    rows.push_back(band("hess.so.v_pattern", "complete SO palsy: V pattern (ET down minus ET up, 30 deg)", "PD", v, -15, 15,
                        "clinical: V pattern < 15 PD"));
    rows.push_back(make_lower_bound_row("hess.so_chronic.ht_contralateral_up",
                                        "chronic complete SO palsy: HT in contralateral upgaze (15, 15)", "PD",
                                        lht(chronic, 15, 15), 2,
                                        "Knapp classes I, III, IV (77 %, Helveston 1996): HT in contralateral upgaze",
                                        "check: > 2 PD"));
    rows.push_back(band("hess.so.tilt_difference", "complete SO palsy: HT on 30 deg tilt to the paretic side minus the other",
                        "PD", lht(acute, 0, 0, -30) - lht(acute, 0, 0, 30), 5, 26,
                        "Kono 2009: 10.3 +- 5.6 PD without SO atrophy, 20.1 +- 5.5 with (band 5-26)"));
  }
  // The normal patient on a head tilt.
  {
    const PatientEyes n = build_patient_eyes(example("normal", model), "");
    double worst = 0;
    for (double tilt : {-45.0, -30.0, 30.0, 45.0})
      for (Side f : {Side::Right, Side::Left}) {
        const HessPoint p = point(n, f, 0, 0, tilt);
        worst = max_or_nan(worst, max_or_nan(std::abs(rad_to_pd(p.hd)), std::abs(rad_to_pd(p.vd))));
      }
    rows.push_back(band("hess.normal.tilt_deviation", "normal patient: largest deviation on a 30-45 deg head tilt", "PD",
                        worst, 0, 1, "normal: < 1 PD at any tilt"));
    const HessPoint p = point(n, Side::Right, 0, 0, 30);
    ValidationRow r = band("hess.normal.counter_roll_30", "normal patient: counter-roll of the fixing eye on a 30 deg tilt",
                           "deg", units::rad_to_deg(p.fixing_eye.torsion), 3, 8,
                           "Otero-Millan 2017: 4.6 deg; Yang 2023: gain 0.17-0.18; band 3-8 deg");
    r.kind = RowKind::Calibration;  // the gain is Otero-Millan's 4.6/30 (docs/clinical.md §Head tilt)
    rows.push_back(r);
  }
  // Dose–response on a comitant esotropia (both MRs 2 mm short: a symmetric, mechanical ET).
  {
    const std::string eso = R"("muscles":{"MR":{"optimal_fiber_length_change_mm":-2}})";
    auto et = [&](const std::string& right_surgeries, const std::string& left_surgeries) {
      const Patient p = patient_from("{\"right\":{" + eso + (right_surgeries.empty() ? "" : ",\"surgeries\":[" + right_surgeries + "]") +
                                     "},\"left\":{" + eso + (left_surgeries.empty() ? "" : ",\"surgeries\":[" + left_surgeries + "]") + "}}",
                                     model);
      return rad_to_pd(point(build_patient_eyes(p, ""), Side::Left, 0, 0).hd);
    };
    const double pre = et("", "");
    rows.push_back(band("dose.comitant.mr_recession", "unilateral MR recession, 0-6 mm, comitant ET: correction per mm",
                        "PD/mm", (pre - et(R"({"type":"recession","muscle":"MR","mm":6})", "")) / 6, 2.7, 4.6,
                        "Zak 1986: 5/6/7 mm -> 17/24/32 PD (2.7-4.6 PD/mm)", "too strong", "too weak"));
    rows.push_back(band("dose.comitant.lr_resection", "unilateral LR resection, 0-6 mm, comitant ET: correction per mm",
                        "PD/mm", (pre - et(R"({"type":"resection","muscle":"LR","mm":6})", "")) / 6, 2, 3,
                        "Parks: ~2.5 PD/mm (band 2-3)", "too strong", "too weak"));
    rows.push_back(band("dose.comitant.bmr_5_5", "bilateral MR recession 2 x 5.5 mm, comitant ET: correction", "PD",
                        pre - et(R"({"type":"recession","muscle":"MR","mm":5.5})", R"({"type":"recession","muscle":"MR","mm":5.5})"),
                        35, 45, "Hunter/Parks tables: ET 40 PD -> BMR 5.5 mm (35-45 PD)", "too strong", "too weak"));
  }
  // Transpositions for the chronic complete VI palsy, each with a 5 mm MR recession.
  {
    const Patient vi = example("r-vi-chronic", model);
    const double pre = et_pd(build_patient_eyes(vi, ""), 0, 0);
    for (const char* plan : {"hummelsheim", "jensen", "augmented-vrt", "augmented-srt"}) {
      const double post = et_pd(build_patient_eyes(vi, plan), 0, 0);
      rows.push_back(band(std::string("surgery.chronic_vi.") + plan + ".change",
                          std::string("chronic complete VI palsy, MR recession 5 mm + ") + plan + ": ET change", "PD",
                          pre - post, 26, 58,
                          "Hummelsheim 42 +- 16, Jensen 42 +- 12 PD; SRT + MR recession 33.8 PD (band 26-58)",
                          "too strong", "too weak"));
      rows.push_back(band(std::string("surgery.chronic_vi.") + plan + ".post_op", std::string("the same: post-op primary deviation"),
                          "PD", post, -10, 20, "clinical post-op results: -10 to +20 PD", "too eso", "too exo"));
    }
  }
  return rows;
}

}  // namespace eyesim::clinical
