#include "eyesim/engine/muscle.hpp"

#include <algorithm>

namespace eyesim {

MuscleTension compute_muscle_tension(const MuscleParameters& m, double path_length, double a,
                                     double lengthening_speed, bool with_potential) {
  MuscleTension out;
  const double l_opt = m.optimal_fiber_length;
  const double l_min_norm = m.active_force_length.min_norm_active_fiber_length;
  const double l_norm = (path_length - m.tendon_slack_length) / l_opt - m.curve_length_offset;
  out.buckled = l_norm < l_min_norm;
  out.norm_fiber_length = out.buckled ? l_min_norm : l_norm;
  const CurveValue fl = m.curves.active_force_length.evaluate(out.norm_fiber_length);
  const CurveValue fpe = m.curves.passive_force_length.evaluate(out.norm_fiber_length);
  // A buckled tendon transmits no fibre velocity (OpenSim: v_f = 0, f_V = 1).
  const double v_norm =
      out.buckled ? 0.0 : lengthening_speed / (m.max_contraction_velocity * l_opt);
  out.force_velocity = m.curves.force_velocity(v_norm);
  out.active_force_length = fl.y;
  out.passive_force = fpe.y;
  const double F = m.max_isometric_force;
  // U = F_max·l_opt·(a·∫f_L + ∫f_PE), integrals from the curves' starts. Constant while slack.
  const double ka = m.active_force_scale, kp = m.passive_force_scale;
  if (with_potential)
    out.potential = F * l_opt *
                  (ka * a * m.curves.active_force_length.integral(out.norm_fiber_length) +
                   kp * m.curves.passive_force_length.integral(out.norm_fiber_length));
  if (out.buckled) return out;  // a slack tendon transmits nothing
  const double t = F * (ka * a * fl.y * out.force_velocity + kp * fpe.y);
  if (t <= 0) return out;  // tension cannot push (curves are >= 0, but guard extrapolation)
  out.tension = t;
  out.dtension_dactivation = F * ka * fl.y * out.force_velocity;
  out.dtension_dlength = F * (ka * a * fl.dydx * out.force_velocity + kp * fpe.dydx) / l_opt;
  return out;
}

}  // namespace eyesim
