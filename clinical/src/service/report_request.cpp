#include <cmath>
#include <cstdio>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_report.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

std::string pct(double x) { return std::to_string(static_cast<int>(std::lround(100 * x))) + " %"; }
std::string mm(double x_mm) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", x_mm);
  return b;
}

}  // namespace

std::vector<std::string> describe_parameter_changes(const PatientEye& e) {
  using units::m_to_mm;
  std::vector<std::string> out;
  for (Muscle m : kAllMuscles) {
    const MuscleParameters &p = e.model.muscles[m], &r = e.reference.muscles[m];
    const std::string name = std::string(muscle_name(m)) + ": ";
    auto add = [&](const std::string& what) { out.push_back(name + what); };
    if (e.innervation.gain[m] != 1) add("innervation gain " + pct(e.innervation.gain[m]));
    if (e.innervation.phasic_gain[m] != 1) add("phasic (version) gain " + pct(e.innervation.phasic_gain[m]));
    if (p.activation_cap != r.activation_cap) add("maximum activation " + pct(p.activation_cap));
    if (p.passive_force_scale != r.passive_force_scale) add("passive stiffness x" + signed_fixed(p.passive_force_scale, 2).substr(1));
    if (p.active_force_scale != r.active_force_scale) add("contractile force x" + signed_fixed(p.active_force_scale, 2).substr(1));
    if (p.max_isometric_force != r.max_isometric_force)
      add("maximum force " + signed_fixed(units::N_to_gf(p.max_isometric_force), 1).substr(1) + " g");
    if ((p.p_EIns - r.p_EIns).norm() > 1e-7) add("insertion moved " + mm(m_to_mm((p.p_EIns - r.p_EIns).norm())));
    if ((p.p_OPul - r.p_OPul).norm() > 1e-7) add("pulley moved " + mm(m_to_mm((p.p_OPul - r.p_OPul).norm())));
    if (std::abs(p.tendon_slack_length - r.tendon_slack_length) > 1e-7)
      add("tendon " + signed_fixed(m_to_mm(p.tendon_slack_length - r.tendon_slack_length), 1) + " mm");
    if (std::abs(p.optimal_fiber_length - r.optimal_fiber_length) > 1e-7)
      add("fibre length " + signed_fixed(m_to_mm(p.optimal_fiber_length - r.optimal_fiber_length), 1) + " mm");
    for (Muscle j : kAllMuscles) {
      const double w = e.innervation.routing(static_cast<int>(m), static_cast<int>(j));
      if (m != j && w != 0) add("co-innervated by the " + std::string(muscle_name(j)) + " command (" + pct(w) + ")");
      if (m == j && w != 1) add("own command routed at " + pct(w));
    }
  }
  return out;
}

ReportData run_report_request(const ReportRequest& rq) {
  ReportData out;
  out.patient = rq.patient.patient;
  HessRequest hr;
  hr.patient = rq.patient;
  hr.scenario = rq.scenario;
  hr.pd_units = rq.pd_units;
  out.hess = run_hess_request(hr);
  const PatientEyes eyes = build_patient_eyes(out.patient, rq.scenario);
  for (Side side : {Side::Right, Side::Left})
    out.parameter_changes[side == Side::Right ? 0 : 1] = describe_parameter_changes(eyes.eye(side));
  if (!rq.compare_with) return out;
  hr.scenario = *rq.compare_with;
  out.comparison = run_hess_request(hr);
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
