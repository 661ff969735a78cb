#include "eyesim/clinical/validation.hpp"

#include <cmath>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

constexpr auto make_row = make_validation_row;

// Primary-position horizontal deviation [PD] with the left (healthy) eye fixing: the measured
// "primary deviation" of a right-eye disorder.
double primary_hd_pd(const Patient& p) {
  const auto charts = compute_hess(build_patient_eyes(p, ""), {HessTarget{"primary", {0, 0}}}, {Side::Left});
  return units::rad_to_pd(charts[0].points[0].hd);
}

Patient with_right_surgery(Patient p, const Surgery& s) {
  p.right.surgeries.push_back(s);
  return p;
}

}  // namespace

std::vector<ValidationRow> run_clinical_validation() {
  std::vector<ValidationRow> rows;
  const Patient eso = load_patient("r-esotropia-plan");
  const double pre = primary_hd_pd(eso);
  {
    const double slope = (pre - primary_hd_pd(with_right_surgery(eso, {SurgeryType::Recession, Muscle::MR, 4, {}}))) / 4;
    rows.push_back(make_row("dose.mr_recession", "MR recession dose-response (0-4 mm, example ET)", "PD/mm", slope, 4,
                            1, "Hunter table ~3 PD/mm; Parks ~5 PD/mm (reference/clinical-conventions.md c4)",
                            "range 3-5 PD/mm between the two clinical rules"));
  }
  {
    const double slope = (pre - primary_hd_pd(with_right_surgery(eso, {SurgeryType::Resection, Muscle::LR, 3, {}}))) / 3;
    ValidationRow r = make_row("dose.lr_resection", "LR resection dose-response (0-3 mm, example ET)", "PD/mm", slope,
                               2.5, 1, "Parks: observed LR resection ~2.5 PD/mm (reference/clinical-conventions.md c4)",
                               "");
    if (!r.pass) {
      r.limitation = true;
      r.note = "too strong: the SEE++ surgical loss (+2 mm) plus a passive force that stiffens quickly past the "
               "optimum make each mm of resection pull more than in patients; docs/validation.md";
    }
    rows.push_back(r);
  }
  const Patient vi100 = parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"vi100","eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":1}]}}})");
  const double et = primary_hd_pd(vi100);
  {
    ValidationRow r = make_row("hess.complete_vi_palsy", "complete VI palsy: primary esotropia", "PD", et, 70, 20,
                               "Lee et al. 2018 (PLOS ONE, FEM): complete VI palsy -> 70 PD (34 deg)", "");
    if (!r.pass) {
      r.limitation = true;
      r.note = "too small: with the tonic law (a0 = 0.1) the LR contributes only ~10 g at primary, so losing it "
               "turns the eye ~10 deg; large clinical palsy angles also involve MR contracture (not modelled here)";
    }
    rows.push_back(r);
  }
  {
    const double after = primary_hd_pd(with_right_surgery(vi100, {SurgeryType::Transposition, std::nullopt, 0, Transposition::Hummelsheim}));
    ValidationRow r = make_row("surgery.hummelsheim_fraction", "Hummelsheim: fraction of a complete VI palsy ET corrected",
                               "%", 100 * (et - after) / et, 40, 15, "Lee et al. 2018 (FEM): -28 of 70 PD", "");
    if (!r.pass) {
      r.limitation = true;
      r.note = "our transposition moves the whole SR and IR insertions half-way to the LR (one muscle stands for the "
               "transposed half): too strong; docs/clinical.md";
    }
    rows.push_back(r);
  }
  {
    const Patient vi = load_patient("r-vi-palsy");
    const auto charts = compute_hess(build_patient_eyes(vi, ""), {HessTarget{"primary", {0, 0}}});
    const double secondary = units::rad_to_deg(charts[0].points[0].hd), primary = units::rad_to_deg(charts[1].points[0].hd);
    ValidationRow r{"hess.secondary_over_primary", "50 % VI palsy: secondary / primary deviation", "ratio",
                    secondary / primary, 1, 0, "clinical rule: secondary deviation > primary deviation (Hering)",
                    "check: ratio > 1", secondary > primary};
    rows.push_back(r);
  }
  return rows;
}

}  // namespace eyesim::clinical
