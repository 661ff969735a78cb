// The Hess procedure's drives and step (A), the search for the intended gaze (hess_drive.hpp).
#include "hess_drive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "eyesim/engine/active_pulley.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical::detail {
namespace {

using units::deg_to_rad;
using Mat3x6 = Eigen::Matrix<double, 3, kNumMuscles>;
using Mat6x2 = Eigen::Matrix<double, kNumMuscles, 2>;

constexpr double kFdStep = 1e-4;  // forward-difference step in c [rad]
// Iterations the sensitivity search may take before the original search decides instead. Reachable
// targets take 0–6 (at most 15 over every example patient, with and without a 20° head tilt, and
// bench_web's slider); a search still short of T after 12 is in a target's unreachable corner,
// where only the original search's answer is the chart's.
constexpr int kSensitivityIterations = 12;
// Backtracking halvings the sensitivity search may spend in all (over its iterations) before the
// original search decides instead. A step that must be halved again and again is the search
// crawling into a target's unreachable corner: unreachable targets spend 4–12 halvings per
// iteration there. Reachable targets spend none in nearly every search and at most 15 in all over
// every example patient (every scenario, with and without a 20° head tilt, the three-step test) and
// bench_web's slider (docs/benchmarks.md session 8). The original search starts from c = T, so
// where the sensitivity search stops does not change an answer it decides.
constexpr int kSensitivityHalvings = 20;

Eigen::Vector2d vec(const GazeDirection& g) { return {g.az, g.el}; }
GazeDirection gaze(const Eigen::Vector2d& v) { return {v[0], v[1]}; }

// The reference command for gaze c: the prepared one when `prepared` has it, else computed into
// `computed`.
const InnervationResult& command(const PatientEye& eye, const GazeDirection& c, const HessOptions& o,
                                 const PreparedEye* prepared, InnervationResult& computed) {
  if (prepared)
    if (const InnervationResult* u = prepared->find_command(c)) return *u;
  computed = reference_command(eye, c, o);
  return computed;
}

// What the eye's muscles receive for gaze c (route_innervation of the command); false if the
// command's solver failed.
bool activations_for(const PatientEye& eye, const GazeDirection& c, const HessOptions& o, const PreparedEye* prepared,
                     MuscleActivations& a) {
  InnervationResult computed;
  const InnervationResult& u = command(eye, c, o, prepared, computed);
  if (u.status == InnervationStatus::SolverFailed) return false;
  a = route_innervation(eye, u.activations);
  return true;
}

// ∂q/∂a at the equilibrium s, by the implicit function theorem: G(q, a) = ∂V/∂q = 0 there, so
// ∂q/∂a = −H⁻¹·∂G/∂a with H = ∂²V/∂q² and column m of ∂G/∂a = (∂T_m/∂a_m)·∂L_m/∂q [rad per unit
// activation]. False if H is singular. Not for eyes with coordinated pulleys (their generalized
// force is not ∂V/∂q, statics.cpp).
// H and ∂G/∂a come with the drive (Settled::has_statics); a drive without them (a prepared one) has
// them evaluated here, the same numbers.
bool pose_sensitivity(const PatientEye& eye, const Settled& s, Mat3x6& dq_da) {
  Settled with;
  const Settled* at = &s;
  if (!s.has_statics) {
    StaticsEvaluation ev;
    evaluate_statics(eye.model, s.activations, s.pose, true, ev);
    with.hessian = ev.hessian;
    for (Muscle m : kAllMuscles)
      with.dG_da.col(static_cast<int>(m)) = ev.muscles[m].tension.dtension_dactivation * ev.muscles[m].path.dlength_dq;
    at = &with;
  }
  const Eigen::FullPivLU<Mat3> lu(at->hessian);
  if (!lu.isInvertible()) return false;
  dq_da = -lu.solve(at->dG_da);
  return true;
}

// The step of c towards T for Jacobian J, at most 10°; false if J is (nearly) singular: the command
// is saturated and F cannot go further.
bool newton_step(const Eigen::Matrix2d& J, const Eigen::Vector2d& residual, Eigen::Vector2d& step) {
  if (std::abs(J.determinant()) < 1e-6) return false;
  step = J.inverse() * residual;
  const double cap = deg_to_rad(10);
  if (step.norm() > cap) step *= cap / step.norm();
  return true;
}

// Backtracking along `step` from the current c until the error falls (12 halvings, |c| <= 60°);
// `solve(cn, dc)` drives F at cn = c + dc. True (and r moved to cn) if it fell. `halvings`, if not
// null, is a budget: each halving spends one, and none left is a failure.
template <typename Solve>
bool backtrack(IntendedGaze& r, Eigen::Vector2d step, const Eigen::Vector2d& T, const Solve& solve,
               int* halvings = nullptr) {
  for (int ls = 0; ls < 12; ++ls, step *= 0.5) {
    if (ls > 0 && halvings && (*halvings)-- <= 0) return false;
    const Eigen::Vector2d cn = r.c + step;
    if (cn.cwiseAbs().maxCoeff() > deg_to_rad(60)) continue;
    const Settled sn = solve(cn, step);
    const double err = sn.converged ? (vec(sn.gaze) - T).norm() : 1e9;
    if (err < r.err) {
      r.c = cn;
      r.fixing = sn;
      r.err = err;
      return true;
    }
  }
  return false;
}

// The original search: Newton on c whose Jacobian is a forward difference of two whole drives
// (each a command and an equilibrium warm-started from the current pose), drives from primary.
IntendedGaze search_with_drive_differences(const PatientEye& fe, const Eigen::Vector2d& T, const HessOptions& o,
                                           const PreparedEye* fp) {
  IntendedGaze r;
  r.from_primary = true;
  r.c = T;
  r.fixing = drive(fe, gaze(r.c), o, nullptr, fp, ColdStart::Primary);
  r.err = r.fixing.converged ? (vec(r.fixing.gaze) - T).norm() : 1e9;
  for (int it = 0; it < o.max_iterations && r.err > o.tolerance && r.fixing.converged; ++it) {
    const Settled s = r.fixing;
    Eigen::Matrix2d J;
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d cp = vec(fd_probe_gaze(gaze(r.c), k));
      const Settled sp = drive(fe, gaze(cp), o, &s.pose, fp, ColdStart::Primary);
      ok = ok && sp.converged;
      J.col(k) = (vec(sp.gaze) - vec(s.gaze)) / kFdStep;
    }
    Eigen::Vector2d step;
    if (!ok || !newton_step(J, T - vec(s.gaze), step)) break;
    const bool improved = backtrack(r, step, T, [&](const Eigen::Vector2d& cn, const Eigen::Vector2d&) {
      return drive(fe, gaze(cn), o, &s.pose, fp, ColdStart::Primary);
    });
    if (!improved) break;
  }
  return r;
}

// Newton on c with J = ∂gaze/∂q · ∂q/∂a · ∂a/∂c: ∂q/∂a analytic (pose_sensitivity), ∂a/∂c by
// forward differences of the command alone (two commands, no equilibrium); each trial drive is
// warm-started from the pose the linearisation predicts.
IntendedGaze search_with_sensitivity(const PatientEye& fe, const Eigen::Vector2d& T, const HessOptions& o,
                                     const PreparedEye* fp) {
  IntendedGaze r;
  r.c = T;
  r.fixing = drive(fe, gaze(r.c), o, nullptr, fp, ColdStart::CommandPose);
  r.err = r.fixing.converged ? (vec(r.fixing.gaze) - T).norm() : 1e9;
  Eigen::Matrix<double, 2, 3> dg_dq = Eigen::Matrix<double, 2, 3>::Zero();  // gaze_from_fick: (∓h, v)
  dg_dq(0, 0) = fe.model.side == Side::Right ? -1.0 : 1.0;
  dg_dq(1, 1) = 1.0;
  const int iterations = std::min(o.max_iterations, kSensitivityIterations);
  int halvings = kSensitivityHalvings;
  for (int it = 0; it < iterations && r.err > o.tolerance && r.fixing.converged; ++it) {
    const Settled s = r.fixing;
    Mat3x6 dq_da;
    if (!pose_sensitivity(fe, s, dq_da)) break;
    Mat6x2 da_dc;
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d cp = vec(fd_probe_gaze(gaze(r.c), k));
      MuscleActivations ap;
      ok = ok && activations_for(fe, gaze(cp), o, fp, ap);
      for (int i = 0; i < kNumMuscles; ++i) da_dc(i, k) = (ap.values[i] - s.activations.values[i]) / kFdStep;
    }
    const Eigen::Matrix<double, 3, 2> dq_dc = dq_da * da_dc;
    Eigen::Vector2d step;
    if (!ok || !newton_step(dg_dq * dq_dc, T - vec(s.gaze), step)) break;
    const bool improved = backtrack(r, step, T, [&](const Eigen::Vector2d& cn, const Eigen::Vector2d& dc) {
      const Eigen::Vector3d dq = dq_dc * dc;
      const FickAngles guess{s.pose.h + dq[0], s.pose.v + dq[1], s.pose.t + dq[2]};
      const Settled sn = drive(fe, gaze(cn), o, &guess, fp, ColdStart::CommandPose);
      return sn.converged ? sn : drive(fe, gaze(cn), o, &s.pose, fp, ColdStart::CommandPose);  // a poor prediction
    }, &halvings);
    if (!improved) break;
  }
  return r;
}

}  // namespace

Settled drive(const PatientEye& eye, const GazeDirection& c, const HessOptions& o, const FickAngles* warm,
              const PreparedEye* prepared, ColdStart cold) {
  const PreparedDrive* d = prepared ? prepared->find(c) : nullptr;
  if (d && eye.healthy && !warm && cold == ColdStart::CommandPose)
    return Settled{d->settled, d->pose, d->settled_gaze, d->activations};
  Settled s;
  InnervationResult computed;
  const InnervationResult& u = command(eye, c, o, prepared, computed);
  if (u.status == InnervationStatus::SolverFailed) return s;
  const MuscleActivations a = route_innervation(eye, u.activations);
  const FickAngles* start = warm ? warm : cold == ColdStart::CommandPose ? &u.pose : nullptr;
  const EquilibriumResult e = solve_equilibrium(eye.model, a, {}, start);
  s.activations = a;
  s.converged = e.converged();
  s.pose = e.pose;
  s.gaze = gaze_from_fick(eye.model.side, e.pose);
  s.has_statics = true;
  s.hessian = e.hessian;
  for (Muscle m : kAllMuscles)
    s.dG_da.col(static_cast<int>(m)) = e.muscles[m].tension.dtension_dactivation * e.muscles[m].path.dlength_dq;
  return s;
}

InnervationResult reference_command(const PatientEye& eye, const GazeDirection& c, const HessOptions& o) {
  const double roll = counter_roll(eye.model.side, o);
  const InnervationOptions law = hess_command_options(o);
  if (roll == 0) return innervate_gaze(eye.reference, c, TorsionRule::Listing, law);
  const FickAngles q = fick_from_gaze(eye.model.side, c, 0.0);
  return innervate_gaze(eye.reference, c, TorsionRule::Fixed, law, compute_listing_torsion(q.h, q.v) + roll);
}

GazeDirection fd_probe_gaze(const GazeDirection& c, int k) {
  GazeDirection p = c;
  (k == 0 ? p.az : p.el) += kFdStep;
  return p;
}

InnervationOptions hess_command_options(const HessOptions& o) {
  InnervationOptions law = o.innervation;
  law.compute_metabolic_rate = false;
  return law;
}

IntendedGaze find_intended_gaze(const PatientEye& fixing, const Eigen::Vector2d& T, const HessOptions& o,
                                const PreparedEye* prepared) {
  if (!has_coordinated_pulleys(fixing.model)) {
    IntendedGaze r = search_with_sensitivity(fixing, T, o, prepared);
    if (r.err <= o.tolerance) return r;
  }
  return search_with_drive_differences(fixing, T, o, prepared);
}

PreparedDrive compute_prepared_drive(const PatientEye& eye, const GazeDirection& c) {
  PreparedDrive d;
  d.gaze = c;
  d.command = reference_command(eye, c, HessOptions{});
  const Settled s = drive(eye, c, HessOptions{}, nullptr, nullptr, ColdStart::CommandPose);
  d.settled = s.converged;
  d.pose = s.pose;
  d.settled_gaze = s.gaze;
  d.activations = s.activations;
  return d;
}

}  // namespace eyesim::clinical::detail
