#include "eyesim/engine/muscle.hpp"

#include <algorithm>
#include <cmath>

namespace eyesim {

MuscleTension compute_muscle_tension(const MuscleParameters& m, double path_length, double a,
                                     double lengthening_speed, bool with_potential) {
  MuscleTension out;
  const double l_opt = m.optimal_fiber_length;
  const double l_min_norm = m.active_force_length.min_norm_active_fiber_length;
  const double l_norm = (path_length - m.tendon_slack_length) / l_opt - m.curve_length_offset;
  out.buckled = l_norm < l_min_norm;
  out.norm_fiber_length = out.buckled ? l_min_norm : l_norm;
  // f_L, f_PE and their integrals: the Millard curves, or the LTI law's D and P (lti_muscle.hpp).
  const bool lti = m.law == MuscleLaw::Lti, lti_pe = lti && m.lti.exponential_passive;
  LtiCurveValue d, pe;
  if (lti) d = lti_developed_tension(m.lti, out.norm_fiber_length);
  if (lti_pe) pe = lti_passive_tension(m.lti, out.norm_fiber_length);
  // Each curve's value and, for the potential, its integral from one solve (evaluate_with_integral).
  double fl_integral = d.integral, fpe_integral = pe.integral;
  auto curve = [&](const SmoothSegmentedCurve& c, double& integral) {
    return with_potential ? c.evaluate_with_integral(out.norm_fiber_length, integral) : c.evaluate(out.norm_fiber_length);
  };
  const CurveValue fl = lti ? CurveValue{d.y, d.dydx} : curve(m.curves.active_force_length, fl_integral);
  const CurveValue fpe = lti_pe ? CurveValue{pe.y, pe.dydx} : curve(m.curves.passive_force_length, fpe_integral);
  // A buckled tendon transmits no fibre velocity (OpenSim: v_f = 0, f_V = 1).
  const double v_norm =
      out.buckled ? 0.0 : lengthening_speed / (m.max_contraction_velocity * l_opt);
  out.force_velocity = v_norm == 0 ? m.curves.force_velocity_at_rest : m.curves.force_velocity(v_norm);
  out.active_force_length = fl.y;
  out.passive_force = fpe.y;
  const double F = m.max_isometric_force;
  // U = F_max·l_opt·(a·∫f_L + ∫f_PE), integrals from the curves' starts. Constant while slack.
  const double ka = m.active_force_scale, kp = m.passive_force_scale;
  if (with_potential)
    out.potential = F * l_opt * (ka * a * fl_integral + kp * fpe_integral);
  if (out.buckled) return out;  // a slack tendon transmits nothing
  const double t = F * (ka * a * fl.y * out.force_velocity + kp * fpe.y);
  if (t <= 0) return out;  // tension cannot push (curves are >= 0, but guard extrapolation)
  out.tension = t;
  out.dtension_dactivation = F * ka * fl.y * out.force_velocity;
  out.dtension_dlength = F * (ka * a * fl.dydx * out.force_velocity + kp * fpe.dydx) / l_opt;
  return out;
}

double active_force_length_at(const MuscleParameters& m, double l) {
  return m.law == MuscleLaw::Lti ? lti_developed_tension(m.lti, l).y : m.curves.active_force_length(l);
}

namespace {

double tendon_force(const MuscleParameters& m, double path_length, double fiber_length) {
  return m.curves.tendon_force_length((path_length - fiber_length) / m.tendon_slack_length);
}

}  // namespace

ElasticTendonMuscle compute_elastic_tendon_muscle(const MuscleParameters& m, double path_length, double fiber_length,
                                                  double a) {
  ElasticTendonMuscle out;
  a = std::clamp(a, 0.0, max_dynamic_activation(m));
  const double ka = m.active_force_scale, kp = m.passive_force_scale, beta = m.fiber_damping;
  const double l_min = m.active_force_length.min_norm_active_fiber_length;
  out.norm_fiber_length = fiber_length / m.optimal_fiber_length - m.curve_length_offset;
  const double l = std::max(out.norm_fiber_length, l_min);
  const double fl = m.curves.active_force_length(l), fpe = m.curves.passive_force_length(l);
  const double ft = tendon_force(m, path_length, fiber_length);
  out.active_force_length = fl;
  out.tension = m.max_isometric_force * ft;
  // g(v) = ka·a·fl·fV(v) + β·v − (ft − kp·fpe), increasing: Newton inside a bisection bracket.
  const double target = ft - kp * fpe, c = ka * a * fl;
  auto g = [&](double v) { return c * m.curves.force_velocity(v) + beta * v - target; };
  double lo = -1.0, hi = 1.0;
  while (g(lo) > 0) lo *= 2;
  while (g(hi) < 0) hi *= 2;
  double v = std::clamp(c > 0 ? 0.0 : target / beta, lo, hi);
  for (int it = 0; it < 100; ++it) {
    const CurveValue fv = m.curves.force_velocity.evaluate(v);
    const double r = c * fv.y + beta * v - target;
    if (r > 0) hi = v; else lo = v;
    const double d = c * fv.dydx + beta;
    double next = v - r / d;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - v) < 1e-14) { v = next; break; }
    v = next;
  }
  if (out.norm_fiber_length <= l_min && v < 0) v = 0;  // a fibre at its minimum length stops
  out.force_velocity = m.curves.force_velocity(v);
  out.fiber_velocity = v * m.max_contraction_velocity * m.optimal_fiber_length;
  out.active_force = m.max_isometric_force * c * out.force_velocity;
  return out;
}

double compute_static_fiber_length(const MuscleParameters& m, double path_length, double a) {
  a = std::clamp(a, 0.0, max_dynamic_activation(m));
  const double l_min = m.active_force_length.min_norm_active_fiber_length;
  // h(l_M) = fibre force at rest − tendon force: the tendon term falls steeply with l_M.
  auto h = [&](double lm) {
    const double l = std::max(lm / m.optimal_fiber_length - m.curve_length_offset, l_min);
    return m.active_force_scale * a * m.curves.active_force_length(l) +
           m.passive_force_scale * m.curves.passive_force_length(l) - tendon_force(m, path_length, lm);
  };
  double hi = path_length - m.tendon_slack_length;  // tendon slack: h >= 0
  double lo = (l_min + m.curve_length_offset) * m.optimal_fiber_length;
  if (h(hi) <= 0) return hi;  // the fibre pulls nothing: slack tendon
  if (lo >= hi || h(lo) >= 0) return std::min(lo, hi);
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (h(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace eyesim
