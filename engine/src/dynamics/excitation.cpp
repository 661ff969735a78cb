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

namespace {
Muscle antagonist_of(Muscle m) {
  switch (m) {
    case Muscle::LR: return Muscle::MR;
    case Muscle::MR: return Muscle::LR;
    case Muscle::SR: return Muscle::IR;
    case Muscle::IR: return Muscle::SR;
    case Muscle::SO: return Muscle::IO;
    case Muscle::IO: return Muscle::SO;
  }
  return m;
}
}  // namespace

double compute_burst_height(const PulseStep& p) {
  if (!(p.burst_angular_constant > 0)) return 1.0;
  const double amplitude = std::hypot(p.to.az - p.from.az, p.to.el - p.from.el);
  return 1.0 - std::exp(-amplitude / p.burst_angular_constant);
}

ExcitationFunction make_pulse_step(const EyeModel& right, const EyeModel& left, const PulseStep& p,
                                   const InnervationOptions& law) {
  const Commands start = commands_for(right, left, p.from, law);
  const Commands step = commands_for(right, left, p.to, law);
  // The burst (docs/model.md §Saccades): the burst neurons' rate saturates with the motor error,
  // B = B_max·(1 − exp(−A/A_c)) (van Gisbergen et al. 1981; Broomhead et al. 2000: A_c = 9°), so
  // during the pulse each agonist goes the fraction h = 1 − exp(−A/A_c) of the way from its step
  // level to its burst ceiling (max_dynamic_activation) and each antagonist the same fraction of the
  // way from its step level to silence (inhibitory burst neurons).
  // The brainstem has separate burst generators for the horizontal (PPRF: abducens, and the medial
  // rectus through the MLF) and the vertical–torsional components (riMLF: the cyclovertical
  // muscles), driven by one vectorial motor error (common source: the components of an oblique
  // saccade share its duration). So the horizontal recti get h·|Δaz|/A and the cyclovertical
  // muscles h·|Δel|/A; a muscle of a silent component goes straight to its step (no burst on the
  // small Listing adjustments, which made a torsional transient).
  const double daz = std::abs(p.to.az - p.from.az), del = std::abs(p.to.el - p.from.el);
  const double amplitude = std::hypot(daz, del);
  const double h = compute_burst_height(p);
  const double h_h = amplitude > 0 ? h * daz / amplitude : 0.0;
  const double h_v = amplitude > 0 ? h * del / amplitude : 0.0;
  // The orthogonal correction (solve_pulse): k·∂u/∂n⊥ on every muscle during the pulse, n⊥ the
  // direction perpendicular to the saccade in (az, el) — a small burst of the other component that
  // cancels the sideways pull of the agonists' burst (their moment arms are not exactly in the
  // saccade's plane), as the cerebellum keeps saccades straight.
  const GazeDirection normal = amplitude > 0 ? GazeDirection{-(p.to.el - p.from.el) / amplitude, (p.to.az - p.from.az) / amplitude}
                                             : GazeDirection{0, 0};
  const double dn = units::deg_to_rad(0.5);
  const bool correct = p.orthogonal_correction != 0 || p.left_orthogonal_correction != 0;
  const Commands side_plus = correct ? commands_for(right, left, {p.to.az + dn * normal.az, p.to.el + dn * normal.el}, law)
                                     : step;
  const Commands side_minus = correct ? commands_for(right, left, {p.to.az - dn * normal.az, p.to.el - dn * normal.el}, law)
                                      : step;
  Commands pulse;
  auto burst = [&](const EyeModel& eye, const MuscleActivations& from, const MuscleActivations& to,
                   const MuscleActivations& plus, const MuscleActivations& minus, double k, MuscleActivations& out) {
    for (Muscle m : kAllMuscles) {
      const double g = (m == Muscle::LR || m == Muscle::MR) ? h_h : h_v;
      // Sherrington's reciprocal innervation within each antagonist pair (LR–MR, SR–IR, SO–IO): the
      // member whose step level rises more is the agonist, its partner is inhibited — even where
      // both rise (an oblique saccade into a corner raises the LR a little with the MR).
      const Muscle partner = antagonist_of(m);
      const double change = (to[m] - from[m]) - (to[partner] - from[partner]);
      const double ceiling = max_dynamic_activation(eye.muscles[m]);
      const double b = change > 0 ? to[m] + g * (ceiling - to[m]) : (change < 0 ? to[m] * (1 - g) : to[m]);
      out[m] = std::clamp(b + k * (plus[m] - minus[m]) / (2 * dn), 0.0, ceiling);
    }
  };
  burst(right, start.right, step.right, side_plus.right, side_minus.right, p.orthogonal_correction, pulse.right);
  burst(left, start.left, step.left, side_plus.left, side_minus.left, p.left_orthogonal_correction, pulse.left);
  const double t0 = p.onset, t1r = p.onset + p.pulse_width;
  const double t1l = p.onset + (p.left_pulse_width < 0 ? p.pulse_width : p.left_pulse_width);
  return [start, step, pulse, t0, t1r, t1l](double t, MuscleActivations& r, MuscleActivations& l) {
    r = t < t0 ? start.right : (t < t1r ? pulse.right : step.right);
    l = t < t0 ? start.left : (t < t1l ? pulse.left : step.left);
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

namespace {

struct Landing {
  double along = 0;  ///< progress along the saccade's direction when the eye first stops [rad]
  double across = 0; ///< its distance from the saccade's line, along n⊥ [rad]
};

// Where `eye` first stops (speed below 5 °/s after a peak above 20 °/s, after the pulse) under the
// pulse–step `saccade` with this width and orthogonal correction; the end of the run if it never does.
Landing simulate_landing(const EyeModel& eye, const PulseStep& saccade, double width, double correction,
                         const InnervationOptions& law) {
  PulseStep p = saccade;
  p.pulse_width = p.left_pulse_width = width;
  p.orthogonal_correction = p.left_orthogonal_correction = correction;
  SimulationOptions so;
  so.simulate_left = eye.side == Side::Left;
  so.simulate_right = eye.side == Side::Right;
  const ExcitationFunction u = make_pulse_step(eye, eye, p, law);
  const auto traj = simulate(eye, eye, u, p.onset + width + 0.2, 2000, so);
  const double daz = saccade.to.az - saccade.from.az, del = saccade.to.el - saccade.from.el;
  const double amplitude = std::hypot(daz, del);
  auto measure = [&](const EyeSample& e) {
    const GazeDirection g = gaze_from_fick(eye.side, e.pose);
    const double x = g.az - saccade.from.az, y = g.el - saccade.from.el;
    return Landing{(x * daz + y * del) / amplitude, (-x * del + y * daz) / amplitude};
  };
  double peak = 0;
  for (const auto& s : traj) {
    const EyeSample& e = eye.side == Side::Right ? s.right : s.left;
    const double speed = e.w_OE_O.norm();
    peak = std::max(peak, speed);
    if (s.time > p.onset + width && peak > units::deg_to_rad(20) && speed < units::deg_to_rad(5)) return measure(e);
  }
  return measure(eye.side == Side::Right ? traj.back().right : traj.back().left);
}

}  // namespace

PulseSolution solve_pulse(const EyeModel& eye, const PulseStep& saccade, const InnervationOptions& law) {
  PulseSolution out;
  const double amplitude = std::hypot(saccade.to.az - saccade.from.az, saccade.to.el - saccade.from.el);
  if (amplitude < 1e-6) return out;
  // Alternately: the width by bisection so that the eye stops at the target's distance along the
  // saccade (the landing distance grows with the width), then the correction by a secant step so
  // that it stops on the saccade's line; the sideways error is linear in k to a good approximation.
  auto solve_width = [&](double k) {
    double lo = 0.001, hi = 0.15;
    for (int i = 0; i < 14; ++i) {
      const double mid = 0.5 * (lo + hi);
      (simulate_landing(eye, saccade, mid, k, law).along < amplitude ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // Secant iterations on e(k) = the sideways error with the width re-solved for each k; the first
  // slope from a 1° probe.
  const double tolerance = units::deg_to_rad(0.01), dk = units::deg_to_rad(1.0);
  double k = 0;
  out.width = solve_width(k);
  double e = simulate_landing(eye, saccade, out.width, k, law).across;
  double k_prev = k + dk;
  double e_prev = simulate_landing(eye, saccade, out.width, k_prev, law).across;
  for (int round = 0; round < 8 && std::abs(e) >= tolerance; ++round) {
    if (!(std::abs(e - e_prev) > 1e-12)) break;
    const double k_next = k - e * (k - k_prev) / (e - e_prev);
    k_prev = k, e_prev = e;
    k = k_next;
    out.width = solve_width(k);
    e = simulate_landing(eye, saccade, out.width, k, law).across;
  }
  out.orthogonal_correction = k;
  const Landing last = simulate_landing(eye, saccade, out.width, k, law);
  out.along_error = last.along - amplitude;
  out.across_error = last.across;
  return out;
}

std::array<PulseSolution, 2> solve_pulses(const EyeModel& right, const EyeModel& left, PulseStep& saccade,
                                          const InnervationOptions& law) {
  const PulseSolution r = solve_pulse(right, saccade, law), l = solve_pulse(left, saccade, law);
  saccade.pulse_width = r.width;
  saccade.orthogonal_correction = r.orthogonal_correction;
  saccade.left_pulse_width = l.width;
  saccade.left_orthogonal_correction = l.orthogonal_correction;
  return {r, l};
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
