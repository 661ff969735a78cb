#include "eyesim/engine/innervation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

#include "box_qp.hpp"
#include "eyesim/engine/metabolics.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/orbital_tissue.hpp"
#include "innervation_ipopt.hpp"

namespace eyesim {

std::string_view objective_name(InnervationObjective o) {
  switch (o) {
    case InnervationObjective::Effort: return "effort";
    case InnervationObjective::Weighted: return "weighted";
    case InnervationObjective::Tonic: return "tonic";
    case InnervationObjective::Metabolic: return "metabolic";
  }
  return "unknown";
}

std::optional<InnervationObjective> objective_from_name(std::string_view name) {
  for (auto o : {InnervationObjective::Effort, InnervationObjective::Weighted, InnervationObjective::Tonic,
                 InnervationObjective::Metabolic})
    if (objective_name(o) == name) return o;
  return std::nullopt;
}

std::string_view status_name(InnervationStatus s) {
  switch (s) {
    case InnervationStatus::Solved: return "solved";
    case InnervationStatus::Unreachable: return "unreachable";
    case InnervationStatus::SolverFailed: return "solver_failed";
  }
  return "unknown";
}

TorqueBalance compute_torque_balance(const EyeModel& eye, const FickAngles& q) {
  TorqueBalance tb;
  OrientationJet jet;
  compute_orientation_jet(eye.side, q, false, jet);
  tb.b = compute_orbital_tissue(eye, q, jet.R).torque_O;
  for (Muscle m : kAllMuscles) {
    const MuscleParameters& p = eye.muscles[m];
    MusclePath path;
    compute_muscle_path(p, eye.globe_radius, jet, false, path);
    // T = F_max·(a·f_L + f_PE) at zero velocity: split into the part per unit a and the rest.
    const MuscleTension t0 = compute_muscle_tension(p, path.length, 0.0, 0.0, false);  // no potential needed
    const double per_a = t0.buckled ? 0.0 : p.max_isometric_force * p.active_force_scale * t0.active_force_length;
    tb.passive_tension[m] = t0.tension;
    tb.active_tension_per_a[m] = per_a;
    tb.norm_fiber_length[m] = t0.norm_fiber_length;
    tb.A.col(static_cast<int>(m)) = per_a * path.moment_arm_O;
    tb.b += t0.tension * path.moment_arm_O;
  }
  return tb;
}

double compute_static_metabolic_rate(const EyeModel& eye, const FickAngles& q, const MuscleActivations& a) {
  const TorqueBalance tb = compute_torque_balance(eye, q);
  double total = 0;
  for (Muscle m : kAllMuscles)
    total += compute_static_metabolic_rate(eye.muscles[m], eye.metabolics, a[m], tb.norm_fiber_length[m]).rate;
  return total;
}

namespace {

using detail::Vec6;

// Bisection of the nearest reachable pose stops when the bracket is below 0.01° (in the largest
// Fick angle of the target).
constexpr double kNearestTolerance = 0.01 * 3.14159265358979323846 / 180.0;

}  // namespace

InnervationOptions clinic_innervation_law() {
  InnervationOptions o;
  o.objective = InnervationObjective::Tonic;
  return o;
}

namespace {

void check_options(const InnervationOptions& o) {
  for (Muscle m : kAllMuscles)
    if (!(o.weights[m] > 0 && std::isfinite(o.weights[m])))
      throw InputError("weights." + std::string(muscle_name(m)), "must be > 0");
  if (!(o.tonic_level >= 0 && o.tonic_level <= 1)) throw InputError("tonic_level", "must be in [0, 1]");
  if (!(o.tolerance > 0)) throw InputError("tolerance", "must be > 0");
}

Vec6 caps_of(const EyeModel& eye) {
  Vec6 cap;
  for (Muscle m : kAllMuscles) cap[static_cast<int>(m)] = eye.muscles[m].activation_cap;
  return cap;
}

// The QP data for the quadratic objectives: ½ Σ w (a − c)².
detail::BoxQp make_qp(const TorqueBalance& tb, const EyeModel& eye, const InnervationOptions& o) {
  detail::BoxQp qp;
  qp.A = tb.A;
  qp.r = -tb.b;
  qp.lo = Vec6::Zero();
  qp.hi = caps_of(eye);
  qp.w = Vec6::Ones();
  qp.c = Vec6::Zero();
  if (o.objective == InnervationObjective::Weighted)
    for (int i = 0; i < 6; ++i) qp.w[i] = o.weights.values[i];
  if (o.objective == InnervationObjective::Tonic) qp.c = Vec6::Constant(o.tonic_level);
  return qp;
}

// The zonotope test of a pose's torque balance: the largest facet violation and the verdict
// (feasible: violation <= tol, or a degenerate A, where the test is not decisive).
struct Reach {
  TorqueBalance tb;
  double violation = 0;
  bool feasible = false;
};
Reach reach_of(const EyeModel& eye, const TorqueBalance& tb, double tol) {
  bool degenerate = false;
  const double v = detail::zonotope_violation(tb.A, -tb.b, Vec6::Zero(), caps_of(eye), &degenerate);
  return {tb, v, v <= tol || degenerate};
}
Reach reach_at(const EyeModel& eye, const FickAngles& q, double tol) {
  return reach_of(eye, compute_torque_balance(eye, q), tol);
}

double objective_value(const InnervationOptions& o, const EyeModel& eye, const TorqueBalance& tb, const Vec6& a) {
  double f = 0;
  for (Muscle m : kAllMuscles) {
    const int i = static_cast<int>(m);
    switch (o.objective) {
      case InnervationObjective::Effort: f += a[i] * a[i]; break;
      case InnervationObjective::Weighted: f += o.weights[m] * a[i] * a[i]; break;
      case InnervationObjective::Tonic: f += (a[i] - o.tonic_level) * (a[i] - o.tonic_level); break;
      case InnervationObjective::Metabolic:
        f += compute_static_metabolic_rate(eye.muscles[m], eye.metabolics, a[i], tb.norm_fiber_length[m]).smooth;
        break;
    }
  }
  return f;
}

// Solves at one fixed pose q whose torque balance is tb; status Solved, Unreachable (infeasible)
// or SolverFailed.
InnervationResult solve_at(const EyeModel& eye, const FickAngles& q, const TorqueBalance& tb,
                           const InnervationOptions& o) {
  InnervationResult res;
  res.target = res.pose = q;
  const bool use_ipopt = o.solver == InnervationSolver::Ipopt ||
                         (o.solver == InnervationSolver::Auto && o.objective == InnervationObjective::Metabolic);
  if (o.solver == InnervationSolver::ActiveSet && o.objective == InnervationObjective::Metabolic)
    throw InputError("solver", "the active-set solver handles the quadratic objectives only; use ipopt for metabolic");
  Vec6 a;
  if (!use_ipopt) {
    const detail::BoxQp qp = make_qp(tb, eye, o);
    const detail::BoxQpResult r = detail::solve_box_qp(qp, o.tolerance);
    res.solver = "active-set";
    res.iterations = r.iterations;
    if (!r.feasible) {
      res.status = InnervationStatus::Unreachable;
      res.solver_status = "infeasible";
      return res;
    }
    res.status = r.converged ? InnervationStatus::Solved : InnervationStatus::SolverFailed;
    res.solver_status = r.converged ? "optimal" : "not_converged";
    a = r.a;
  } else {
    bool degenerate = false;
    const Vec6 cap = caps_of(eye);
    if (detail::zonotope_violation(tb.A, -tb.b, Vec6::Zero(), cap, &degenerate) > o.tolerance && !degenerate) {
      res.solver = "ipopt";
      res.status = InnervationStatus::Unreachable;
      res.solver_status = "infeasible (zonotope test, Ipopt not called)";
      return res;
    }
    detail::IpoptInnervationProblem p;
    p.A = tb.A;
    p.b = tb.b;
    p.cap = cap;
    p.tolerance = std::max(o.tolerance, 1e-10);
    if (o.objective == InnervationObjective::Metabolic) {
      p.metabolic = true;
      p.epsilon = eye.metabolics.smoothing;
      for (Muscle m : kAllMuscles) {
        p.k[static_cast<int>(m)] =
            compute_static_metabolic_rate(eye.muscles[m], eye.metabolics, 0.0, tb.norm_fiber_length[m]).coefficient;
      }
    } else {
      const detail::BoxQp qp = make_qp(tb, eye, o);
      p.w = qp.w;
      p.c = qp.c;
    }
    if (o.warm_start) {
      for (int i = 0; i < 6; ++i) p.start[i] = o.warm_start->values[i];
    } else if (p.metabolic) {
      // Start the non-convex metabolic problem from the minimum-effort answer when there is one.
      InnervationOptions eff = o;
      eff.objective = InnervationObjective::Effort;
      eff.solver = InnervationSolver::ActiveSet;
      const InnervationResult e = solve_at(eye, q, tb, eff);
      if (e.solved())
        for (int i = 0; i < 6; ++i) p.start[i] = std::clamp(e.activations.values[i], 1e-3, cap[i]);
    }
    const detail::IpoptInnervationResult r = detail::solve_innervation_ipopt(p);
    res.solver = "ipopt";
    res.iterations = r.iterations;
    res.solver_status = r.status;
    if (r.status == "Infeasible_Problem_Detected") {
      res.status = InnervationStatus::Unreachable;
      return res;
    }
    res.status = r.succeeded ? InnervationStatus::Solved : InnervationStatus::SolverFailed;
    a = r.a.cwiseMax(Vec6::Zero()).cwiseMin(cap);  // interior-point iterates sit 1e-11 inside
  }
  for (Muscle m : kAllMuscles) {
    const int i = static_cast<int>(m);
    res.activations[m] = a[i];
    res.tensions[m] = tb.passive_tension[m] + tb.active_tension_per_a[m] * a[i];
    if (o.compute_metabolic_rate)
      res.metabolic_rate +=
          compute_static_metabolic_rate(eye.muscles[m], eye.metabolics, a[i], tb.norm_fiber_length[m]).rate;
  }
  res.residual = (tb.A * a + tb.b).norm();
  res.objective = objective_value(o, eye, tb, a);
  if (res.status == InnervationStatus::Solved && !(res.residual <= 100 * std::max(o.tolerance, 1e-10))) {
    res.status = InnervationStatus::SolverFailed;
    res.solver_status += " (residual too large)";
  }
  return res;
}

InnervationResult solve_fixed_pose(const EyeModel& eye, const FickAngles& q, const InnervationOptions& o) {
  return solve_at(eye, q, compute_torque_balance(eye, q), o);
}

// The bisection of the nearest reachable pose along `path` (path(0) feasible, path(1) not): the
// s = k/2ⁿ with path(s) feasible and path(s + 2⁻ⁿ) not, n the first depth at which 2⁻ⁿ·span <=
// kNearestTolerance. Where feasibility along the path changes once (the reachable set seen from
// primary position), that cell is unique and is the one plain bisection from [0, 1] ends in; so
// the cell is found from a guess instead: regula falsi (Illinois) on the zonotope violation, which
// is continuous in s, then the guessed cell's two ends and steps doubling away from them until the
// boundary is bracketed, then bisection over the cells left (none, nearly always: 6 torque balances
// where plain bisection takes ~14). Returns s, with `lo` the test at path(s) (its torque balance).
// r0, r1: the tests at path(0) (feasible) and path(1).
double nearest_reachable_fraction(const EyeModel& eye, const std::function<FickAngles(double)>& path, double tol,
                                  double span, const Reach& r0, const Reach& r1, Reach& lo) {
  int n = 0;
  for (double w = 1; w * span > kNearestTolerance; w *= 0.5) ++n;
  const double cells = std::ldexp(1.0, n);
  double lo_k = 0, hi_k = cells;  // cell indices: path(lo_k/2ⁿ) feasible, path(hi_k/2ⁿ) not
  lo = r0;
  auto feasible_at = [&](double k) {
    Reach r = reach_at(eye, path(std::ldexp(k, -n)), tol);
    if (!r.feasible) {
      hi_k = k;
      return false;
    }
    lo_k = k;
    lo = std::move(r);
    return true;
  };
  // The guess needs the violation's sign change: path(1) infeasible (so its violation > tol) and
  // path(0) feasible by its violation, not only by a degenerate A.
  if (!r1.feasible && r0.violation - tol < 0 && n > 2) {
    double a = 0, b = 1, ga = r0.violation - tol, gb = r1.violation - tol;
    int side = 0;
    double guess = -1;
    for (int it = 0; it < 8 && (b - a) * cells > 1; ++it) {
      const double s = (a * gb - b * ga) / (gb - ga);
      const bool settled = std::abs(s - guess) * cells < 0.25;
      guess = s;
      if (settled) break;
      const double g = reach_at(eye, path(s), tol).violation - tol;
      if (g <= 0) {
        a = s, ga = g;
        if (side == -1) gb *= 0.5;
        side = -1;
      } else {
        b = s, gb = g;
        if (side == 1) ga *= 0.5;
        side = 1;
      }
    }
    const double k = std::clamp(std::floor((guess >= 0 ? guess : 0.5 * (a + b)) * cells), 0.0, cells - 1);
    // The guessed cell's ends, then steps doubling away from it until the boundary is bracketed.
    if (k > lo_k && k < hi_k && feasible_at(k)) {
      for (double step = 1; k + step < hi_k && feasible_at(k + step); step *= 2) {}
    } else {
      for (double step = 1; k - step > lo_k && !feasible_at(k - step); step *= 2) {}
    }
  }
  while (hi_k - lo_k > 1) feasible_at(std::floor(0.5 * (lo_k + hi_k)));
  return std::ldexp(lo_k, -n);
}

// Unreachable target: bisection on s in [0, 1] along `path` (path(0) = primary position,
// path(1) = target) for the most eccentric feasible pose, then its innervation.
InnervationResult solve_with_nearest(const EyeModel& eye, const std::function<FickAngles(double)>& path,
                                     const InnervationOptions& o) {
  const FickAngles target = path(1.0);
  const TorqueBalance tb_target = compute_torque_balance(eye, target);
  InnervationResult res = solve_at(eye, target, tb_target, o);
  if (res.status != InnervationStatus::Unreachable || !o.find_nearest_if_unreachable) return res;
  const Reach r0 = reach_at(eye, path(0.0), o.tolerance);
  if (!r0.feasible) {
    res.reach_fraction = 0;
    res.has_nearest = false;
    res.solver_status += "; primary position is not reachable either";
    return res;
  }
  const double span = std::max({std::abs(target.h), std::abs(target.v), std::abs(target.t)});
  Reach at_lo;
  const double lo = nearest_reachable_fraction(eye, path, o.tolerance, span, r0, reach_of(eye, tb_target, o.tolerance), at_lo);
  InnervationResult near = solve_at(eye, path(lo), at_lo.tb, o);
  near.target = target;
  near.reach_fraction = lo;
  near.has_nearest = near.status == InnervationStatus::Solved;
  near.solver_status = "nearest reachable: " + near.solver_status;
  near.status = InnervationStatus::Unreachable;
  return near;
}

}  // namespace

InnervationResult min_effort_innervation(const EyeModel& eye, const FickAngles& target, const InnervationOptions& o) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  InnervationResult r = solve_with_nearest(
      eye, [&](double s) { return FickAngles{s * target.h, s * target.v, s * target.t}; }, o);
  r.target = target;
  r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

// Brent's minimiser (golden section + parabolic steps) of f on [a, b] to tolerance tol.
double brent_minimize(const std::function<double(double)>& f, double a, double b, double tol) {
  const double golden = 0.3819660112501051;
  double x = a + golden * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx;
  double d = 0, e = 0;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    const double tol1 = tol * std::abs(x) + 1e-12, tol2 = 2 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
    bool golden_step = true;
    if (std::abs(e) > tol1) {
      double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      q = std::abs(q);
      if (std::abs(p) < std::abs(0.5 * q * e) && p > q * (a - x) && p < q * (b - x)) {
        e = d;
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
        golden_step = false;
      }
    }
    if (golden_step) {
      e = (x < m ? b : a) - x;
      d = golden * e;
    }
    const double u = x + (std::abs(d) >= tol1 ? d : (d > 0 ? tol1 : -tol1));
    const double fu = f(u);
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w; fv = fw; w = x; fw = fx; x = u; fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) { v = w; fv = fw; w = u; fw = fu; }
      else if (fu <= fv || v == x || v == w) { v = u; fv = fu; }
    }
  }
  return x;
}

}  // namespace

InnervationResult innervate_gaze(const EyeModel& eye, const GazeDirection& gaze, TorsionRule rule,
                                 const InnervationOptions& o, double fixed_torsion) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  const FickAngles hv = fick_from_gaze(eye.side, gaze, 0.0);
  auto listing_path = [&](double s) { return compute_listing_pose(s * hv.h, s * hv.v); };
  InnervationResult r;
  if (rule == TorsionRule::Listing) {
    r = solve_with_nearest(eye, listing_path, o);
  } else if (rule == TorsionRule::Fixed) {
    r = solve_with_nearest(eye, [&](double s) { return FickAngles{s * hv.h, s * hv.v, s * fixed_torsion}; }, o);
  } else {
    // Free torsion: the t minimising the optimal objective at (h, v, t); infeasible t cost +inf.
    InnervationOptions quiet = o;
    quiet.find_nearest_if_unreachable = false;
    auto cost = [&](double t) {
      const InnervationResult x = solve_fixed_pose(eye, FickAngles{hv.h, hv.v, t}, quiet);
      return x.solved() ? x.objective : std::numeric_limits<double>::infinity();
    };
    const double t_listing = compute_listing_torsion(hv.h, hv.v);
    const double t_best = brent_minimize(cost, t_listing - o.free_torsion_range, t_listing + o.free_torsion_range, 1e-9);
    r = solve_fixed_pose(eye, FickAngles{hv.h, hv.v, t_best}, o);
    if (!r.solved()) r = solve_with_nearest(eye, listing_path, o);  // no feasible torsion at all
  }
  r.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace eyesim
