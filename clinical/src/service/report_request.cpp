#include <cmath>
#include <cstdio>

#include "eyesim/clinical/clinical_words.hpp"
#include "eyesim/clinical/service_report.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {

ReportData run_report_request(const ReportRequest& rq) {
  ReportData out;
  out.patient = rq.patient.patient;
  HessRequest hr;
  hr.patient = rq.patient;
  hr.scenario = rq.scenario;
  hr.pd_units = rq.pd_units;
  const PatientEyes eyes = build_patient_eyes(out.patient, rq.scenario);
  out.hess = chart_patient_eyes(eyes, hr);
  for (Side side : {Side::Right, Side::Left}) {
    const size_t i = side == Side::Right ? 0 : 1;
    out.parameter_changes[i] = describe_parameter_changes(eyes.eye(side));
    const EyeSpec& spec = out.patient.eye(side);
    for (const Disorder& d : spec.disorders) out.eye_descriptions[i].push_back(describe_disorder(d));
    for (const Surgery& s : spec.surgeries) out.eye_descriptions[i].push_back("surgery: " + describe_surgery(s));
    for (const Surgery& s : scenario_surgeries(out.patient, rq.scenario, side))
      out.eye_descriptions[i].push_back("planned: " + describe_surgery(s));
  }
  if (!rq.compare_with) return out;
  hr.scenario = *rq.compare_with;
  try {
    out.comparison = run_hess_request(hr);
  } catch (const InputError& e) {  // an unknown scenario is the comparison's, not the report's
    if (e.where() == "--scenario") throw InputError("compare_with", e.reason());
    throw;
  }
  auto in_unit = [&](double rad) { return rq.pd_units ? units::rad_to_pd(rad) : units::rad_to_deg(rad); };
  const HessChart &before = out.hess.charts[1], &after = out.comparison->charts[1];  // left eye fixing
  for (size_t i = 0; i < before.points.size() && i < after.points.size(); ++i) {
    const HessPoint &a = before.points[i], &b = after.points[i];
    if (a.field != "inner" || !a.converged || !b.converged) continue;
    out.change_per_gaze.push_back({a.target, in_unit(b.hd) - in_unit(a.hd), in_unit(b.vd) - in_unit(a.vd)});
  }
  return out;
}

}  // namespace eyesim::clinical
