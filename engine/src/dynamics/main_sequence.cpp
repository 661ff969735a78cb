#include "eyesim/engine/main_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/frames.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {

std::vector<SaccadeMetrics> compute_main_sequence(const OculomotorModel& model, const std::vector<double>& amplitudes_deg) {
  const InnervationOptions law = clinic_innervation_law();
  std::vector<SaccadeMetrics> out;
  for (double a : amplitudes_deg) {
    if (!(a > 0 && a <= 40)) throw InputError("amplitude_deg", "must be in (0, 40] degrees");
    PulseStep p;
    p.to = GazeDirection{units::deg_to_rad(a), 0};
    const PulseSolution solved = solve_pulse(model.right, p, law);
    p.pulse_width = solved.width;
    p.orthogonal_correction = solved.orthogonal_correction;
    SimulationOptions o;
    o.simulate_left = false;
    const auto traj = simulate(model.right, model.left, make_pulse_step(model.right, model.left, p, law), 0.9, 2000, o);
    SaccadeMetrics m;
    m.amplitude_deg = a;
    double t_on = -1, t_off = -1;
    size_t stop = 0;
    for (size_t i = 0; i < traj.size(); ++i) {
      const auto& s = traj[i];
      // Gaze speed: the rate at which the line of sight turns, |ω − (ω·l)l| — what video-oculography
      // measures; rotation about the line of sight (torsion) does not move the gaze.
      const Vec3 l = compute_line_of_sight(compute_R_OE(Side::Right, s.right.pose));
      const Vec3& w = s.right.w_OE_O;
      const double v = units::rad_to_deg((w - w.dot(l) * l).norm());
      m.peak_velocity_dps = std::max(m.peak_velocity_dps, v);
      if (t_on < 0 && v > 20) t_on = s.time;
      if (t_on >= 0 && t_off < 0 && s.time > t_on + 0.002 && v < 20) t_off = s.time;
      if (stop == 0 && m.peak_velocity_dps > 20 && v < 5) stop = i;
    }
    m.duration_ms = (t_on >= 0 && t_off >= 0) ? (t_off - t_on) * 1e3 : 0;
    const auto gaze = [&](size_t i) { return gaze_from_fick(Side::Right, traj[std::min(i, traj.size() - 1)].right.pose); };
    const size_t later = stop + 1000;  // 500 ms at 2 kHz
    if (stop == 0 || later >= traj.size()) {
      m.landing_error_deg = m.drift_deg = std::numeric_limits<double>::quiet_NaN();  // never stopped: the rows fail
    } else {
      const GazeDirection g0 = gaze(stop), g1 = gaze(later);
      m.landing_error_deg = units::rad_to_deg(std::hypot(g0.az - p.to.az, g0.el - p.to.el));
      m.drift_deg = units::rad_to_deg(std::hypot(g1.az - g0.az, g1.el - g0.el));
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace eyesim
