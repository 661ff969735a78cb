#include "eyesim/engine/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>

#include "eyesim/engine/units.hpp"

namespace eyesim {
namespace {

struct Commands {
  MuscleActivations right, left;
};

Commands commands_for(const EyeModel& right, const EyeModel& left, const GazeDirection& g, const InnervationOptions& law,
                      double distance = 0, double ipd = 0.062) {
  Commands c;
  const InnervationResult r = innervate_gaze(right, eye_gaze_towards(Side::Right, g, distance, ipd), TorsionRule::Listing, law);
  const InnervationResult l = innervate_gaze(left, eye_gaze_towards(Side::Left, g, distance, ipd), TorsionRule::Listing, law);
  if (r.status == InnervationStatus::SolverFailed || l.status == InnervationStatus::SolverFailed)
    throw InputError("gaze", "no innervation found for (" + std::to_string(units::rad_to_deg(g.az)) + ", " +
                                 std::to_string(units::rad_to_deg(g.el)) + ") deg");
  c.right = r.activations;  // an unreachable target gets its nearest reachable innervation
  c.left = l.activations;
  return c;
}

MuscleActivations lerp(const MuscleActivations& a, const MuscleActivations& b, double s) {
  MuscleActivations x;
  for (Muscle m : kAllMuscles) x[m] = a[m] + s * (b[m] - a[m]);
  return x;
}

}  // namespace

GazeDirection eye_gaze_towards(Side side, const GazeDirection& gaze, double distance, double ipd) {
  if (!(distance > 0)) return gaze;
  const Vec3 target = distance * compute_gaze_vector(gaze);
  const Vec3 eye(side == Side::Right ? 0.5 * ipd : -0.5 * ipd, 0, 0);
  const Vec3 d = (target - eye).normalized();
  return {std::atan2(d.x(), d.y()), std::asin(std::clamp(d.z(), -1.0, 1.0))};
}

FiringRateProfile load_firing_rate_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open firing-rate file");
  FiringRateProfile p;
  std::string line;
  std::getline(in, line);
  if (line.rfind("time_s,rate_hz", 0) != 0) throw InputError(path + ":1", "header must be time_s,rate_hz");
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    double t, r;
    if (std::sscanf(line.c_str(), "%lf,%lf", &t, &r) != 2 || !std::isfinite(t) || !std::isfinite(r))
      throw InputError(path + ":" + std::to_string(n), "expected two numbers");
    if (!p.time.empty() && !(t > p.time.back()))
      throw InputError(path + ":" + std::to_string(n), "times must increase");
    p.time.push_back(t);
    p.rate_hz.push_back(r);
  }
  if (p.time.size() < 2) throw InputError(path, "needs at least two samples");
  return p;
}

ExcitationFunction make_firing_rate_input(const FiringRateProfile& profile, double other) {
  auto prof = std::make_shared<FiringRateProfile>(profile);
  return [prof, other](double t, MuscleActivations& r, MuscleActivations& l) {
    const auto& T = prof->time;
    double rate;
    if (t <= T.front()) rate = prof->rate_hz.front();
    else if (t >= T.back()) rate = prof->rate_hz.back();
    else {
      const size_t i = static_cast<size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin()) - 1;
      const double f = (t - T[i]) / (T[i + 1] - T[i]);
      rate = prof->rate_hz[i] + f * (prof->rate_hz[i + 1] - prof->rate_hz[i]);
    }
    const double a = std::clamp((rate - 200.0) / 400.0, 0.0, 1.0);  // seed eq. 7
    for (Muscle m : kAllMuscles) r[m] = l[m] = other;
    r[Muscle::LR] = a;  // a temporal (abducting) saccade of the right eye…
    l[Muscle::MR] = a;  // …and its yoked partner in the left eye
  };
}

ExcitationFunction make_gaze_sequence(const EyeModel& right, const EyeModel& left, const std::vector<GazeKeyframe>& keys,
                                      const InnervationOptions& law, double ramp_step, double ipd) {
  if (keys.empty()) throw InputError("steps", "needs at least one gaze keyframe");
  for (size_t i = 1; i < keys.size(); ++i)
    if (!(keys[i].time > keys[i - 1].time))
      throw InputError("steps/" + std::to_string(i) + "/t", "keyframe times must increase");
  // Piecewise-linear schedule: (time, commands) knots; a step is two knots at the same time.
  struct Knot {
    double t;
    Commands c;
  };
  auto knots = std::make_shared<std::vector<Knot>>();
  Commands prev = commands_for(right, left, keys[0].gaze, law, keys[0].distance, ipd);
  knots->push_back({keys[0].time, prev});
  for (size_t i = 1; i < keys.size(); ++i) {
    const GazeKeyframe& a = keys[i - 1];
    const GazeKeyframe& b = keys[i];
    if (b.ramp) {
      const int n = std::max(1, static_cast<int>(std::ceil((b.time - a.time) / ramp_step)));
      for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        const GazeDirection g{a.gaze.az + s * (b.gaze.az - a.gaze.az), a.gaze.el + s * (b.gaze.el - a.gaze.el)};
        const double dist = a.distance + s * (b.distance - a.distance);
        knots->push_back({a.time + s * (b.time - a.time), commands_for(right, left, g, law, dist, ipd)});
      }
      prev = knots->back().c;
    } else {
      knots->push_back({b.time, prev});  // hold until the step
      prev = commands_for(right, left, b.gaze, law, b.distance, ipd);
      knots->push_back({b.time, prev});
    }
  }
  return [knots](double t, MuscleActivations& r, MuscleActivations& l) {
    const auto& k = *knots;
    if (t <= k.front().t) {
      r = k.front().c.right, l = k.front().c.left;
      return;
    }
    if (t >= k.back().t) {
      r = k.back().c.right, l = k.back().c.left;
      return;
    }
    // Last knot with time <= t (steps: the later of two equal-time knots).
    size_t i = static_cast<size_t>(std::upper_bound(k.begin(), k.end(), t, [](double x, const Knot& n) { return x < n.t; }) -
                                   k.begin()) - 1;
    const Knot& a = k[i];
    const Knot& b = k[i + 1];
    const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1.0;
    r = lerp(a.c.right, b.c.right, s);
    l = lerp(a.c.left, b.c.left, s);
  };
}

ExcitationFunction make_pulse_step(const EyeModel& right, const EyeModel& left, const PulseStep& p,
                                   const InnervationOptions& law) {
  const Commands start = commands_for(right, left, p.from, law);
  const Commands step = commands_for(right, left, p.to, law);
  // The brainstem has separate burst generators for the horizontal (PPRF: abducens, and the medial
  // rectus through the MLF) and the vertical–torsional components (riMLF: the cyclovertical muscles).
  // So the horizontal recti get the pulse gain in proportion to the saccade's horizontal component and
  // the cyclovertical muscles in proportion to its vertical one; a muscle of the other group changes
  // straight to its step level (no gain on the small Listing adjustments, which made a torsional pulse).
  const double daz = std::abs(p.to.az - p.from.az), del = std::abs(p.to.el - p.from.el);
  const double total = daz + del;
  const double gain_h = total > 0 ? p.pulse_gain * daz / total : 0.0;
  const double gain_v = total > 0 ? p.pulse_gain * del / total : 0.0;
  Commands pulse;
  for (Muscle m : kAllMuscles) {
    const double g = (m == Muscle::LR || m == Muscle::MR) ? gain_h : gain_v;
    pulse.right[m] = std::clamp(step.right[m] + g * (step.right[m] - start.right[m]), 0.0, 1.0);
    pulse.left[m] = std::clamp(step.left[m] + g * (step.left[m] - start.left[m]), 0.0, 1.0);
  }
  const double t0 = p.onset, t1 = p.onset + p.pulse_width;
  return [start, step, pulse, t0, t1](double t, MuscleActivations& r, MuscleActivations& l) {
    const Commands& c = t < t0 ? start : (t < t1 ? pulse : step);
    r = c.right;
    l = c.left;
  };
}

ExcitationFunction add_activation_noise(ExcitationFunction base, double sigma, double cutoff_hz, unsigned seed,
                                        double duration) {
  if (!(sigma >= 0)) throw InputError("noise", "sigma must be >= 0");
  if (!(cutoff_hz > 0)) throw InputError("noise", "cutoff must be > 0 Hz");
  constexpr double dt = 1e-3;
  const int n = static_cast<int>(std::ceil(duration / dt)) + 2;
  auto samples = std::make_shared<std::vector<std::array<double, 2 * kNumMuscles>>>(n);
  std::mt19937 rng(seed);
  std::normal_distribution<double> white(0, 1);
  // First-order low-pass y += alpha (x − y); the white input is scaled so y has std sigma.
  const double alpha = 1 - std::exp(-2 * units::kPi * cutoff_hz * dt);
  const double input_sigma = sigma * std::sqrt((2 - alpha) / alpha);
  std::array<double, 2 * kNumMuscles> y{};
  for (auto& v : y) v = sigma * white(rng);  // start in the stationary distribution
  for (int i = 0; i < n; ++i) {
    for (auto& v : y) v += alpha * (input_sigma * white(rng) - v);
    (*samples)[i] = y;
  }
  return [base = std::move(base), samples, dt](double t, MuscleActivations& r, MuscleActivations& l) {
    if (base) base(t, r, l);
    const auto& s = *samples;
    const double x = std::clamp(t / dt, 0.0, static_cast<double>(s.size() - 2));
    const size_t i = static_cast<size_t>(x);
    const double f = x - static_cast<double>(i);
    for (int k = 0; k < kNumMuscles; ++k) {
      r.values[k] += (1 - f) * s[i][k] + f * s[i + 1][k];
      l.values[k] += (1 - f) * s[i][kNumMuscles + k] + f * s[i + 1][kNumMuscles + k];
    }
  };
}

double solve_pulse_width(const EyeModel& eye, const PulseStep& saccade, const InnervationOptions& law) {
  const double amplitude = std::hypot(saccade.to.az - saccade.from.az, saccade.to.el - saccade.from.el);
  if (amplitude < 1e-6) return 0;
  // Signed progress along the saccade direction when the eye first stops after its peak.
  auto landing = [&](double width) {
    PulseStep p = saccade;
    p.pulse_width = width;
    SimulationOptions so;
    so.simulate_left = eye.side == Side::Left;
    so.simulate_right = eye.side == Side::Right;
    const ExcitationFunction u = make_pulse_step(eye, eye, p, law);
    const auto traj = simulate(eye, eye, u, p.onset + width + 0.2, 2000, so);
    double peak = 0;
    for (const auto& s : traj) {
      const EyeSample& e = eye.side == Side::Right ? s.right : s.left;
      const double speed = e.w_OE_O.norm();
      peak = std::max(peak, speed);
      if (s.time > p.onset + width && peak > units::deg_to_rad(20) && speed < units::deg_to_rad(5)) {
        const GazeDirection g = gaze_from_fick(eye.side, e.pose);
        return ((g.az - saccade.from.az) * (saccade.to.az - saccade.from.az) +
                (g.el - saccade.from.el) * (saccade.to.el - saccade.from.el)) /
               amplitude;
      }
    }
    const GazeDirection g = gaze_from_fick(eye.side, (eye.side == Side::Right ? traj.back().right : traj.back().left).pose);
    return ((g.az - saccade.from.az) * (saccade.to.az - saccade.from.az) +
            (g.el - saccade.from.el) * (saccade.to.el - saccade.from.el)) /
           amplitude;
  };
  double lo = 0.001, hi = 0.15;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (landing(mid) < amplitude ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<GazeKeyframe> make_pursuit_keyframes(const GazeDirection& from, const GazeDirection& to, double speed,
                                                 double start, double plant_time_constant) {
  const double daz = to.az - from.az, del = to.el - from.el, angle = std::hypot(daz, del);
  if (!(angle >= units::deg_to_rad(0.1)))
    throw InputError("--pursuit", "the target must differ from the start by at least 0.1 degree");
  const double lead = plant_time_constant * speed / angle;  // lead per unit of the displacement
  const GazeDirection from_lead{from.az + lead * daz, from.el + lead * del};
  const GazeDirection to_lead{to.az + lead * daz, to.el + lead * del};
  const double limit = units::deg_to_rad(40);
  if (std::abs(to_lead.az) > limit || std::abs(to_lead.el) > limit)
    throw InputError("--pursuit", "the pursuit command (target + T x speed) must stay within ±40 degrees");
  const double end = start + angle / speed;
  return {{0, from, false}, {start, from_lead, false}, {end, to_lead, true}, {end + 1e-4, to, false}};
}

}  // namespace eyesim
