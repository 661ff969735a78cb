#include "statics_moving_pulleys.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

namespace eyesim::detail {
namespace {

constexpr double kJacobianStep = 1e-7;  // rad; central differences, error ~ h²·G''' ≪ the tolerance

Vec3 to_vec(const FickAngles& q) { return {q.h, q.v, q.t}; }
FickAngles to_fick(const Vec3& x) { return {x[0], x[1], x[2]}; }

Vec3 residual(const EyeModel& eye, const MuscleActivations& a, const Vec3& x, StaticsEvaluation& ev) {
  evaluate_statics(eye, a, to_fick(x), false, ev);
  return ev.gradient;  // −Jᵀ·(Σ T·m + τ_tissue) for the moving pulleys' muscles, ∂V/∂q for the rest
}

Mat3 jacobian(const EyeModel& eye, const MuscleActivations& a, const Vec3& x) {
  StaticsEvaluation scratch;
  Mat3 Jg;
  for (int k = 0; k < 3; ++k) {
    Vec3 xp = x, xm = x;
    xp[k] += kJacobianStep;
    xm[k] -= kJacobianStep;
    Jg.col(k) = (residual(eye, a, xp, scratch) - residual(eye, a, xm, scratch)) / (2 * kJacobianStep);
  }
  return Jg;
}

}  // namespace

EquilibriumResult solve_equilibrium_moving_pulleys(const EyeModel& eye, const MuscleActivations& a,
                                                   const EquilibriumOptions& opt, const FickAngles* guess) {
  EquilibriumResult res;
  Vec3 x = guess ? to_vec(*guess) : Vec3::Zero();
  StaticsEvaluation ev, trial;
  Vec3 G = residual(eye, a, x, ev);
  res.status = EquilibriumStatus::MaxIterations;
  int it = 0;
  for (;; ++it) {
    if (ev.torque_O.norm() <= opt.tolerance) {
      res.status = EquilibriumStatus::Converged;
      break;
    }
    if (it == opt.max_iterations) break;
    const Eigen::FullPivLU<Mat3> lu(jacobian(eye, a, x));
    Vec3 step = lu.isInvertible() ? Vec3(-lu.solve(G)) : Vec3(-G);
    const double biggest = step.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step) step *= opt.max_step / biggest;
    // The Newton direction descends |G|² wherever the Jacobian is regular.
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      const Vec3 xt = x + lambda * step;
      const Vec3 Gt = residual(eye, a, xt, trial);
      if (std::isfinite(Gt.norm()) && Gt.norm() < (1 - 1e-4 * lambda) * G.norm()) {
        x = xt;
        G = Gt;
        std::swap(ev, trial);
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) {
      res.status = EquilibriumStatus::LineSearchFailed;
      break;
    }
    if (x.cwiseAbs().maxCoeff() > opt.max_angle) {
      res.status = EquilibriumStatus::OutOfRange;
      ++it;
      break;
    }
  }
  evaluate_statics(eye, a, to_fick(x), true, ev);
  res.iterations = it;
  res.pose = to_fick(x);
  res.R_OE = ev.R_OE;
  res.gaze = compute_gaze_direction(ev.R_OE);
  res.residual_torque_O = ev.torque_O;
  res.residual = ev.torque_O.norm();
  res.muscles = ev.muscles;
  res.tissue = ev.tissue;
  res.hessian = ev.hessian;
  const Eigen::EigenSolver<Mat3> eig(jacobian(eye, a, x));
  res.stable = eig.eigenvalues().real().minCoeff() > 0;
  return res;
}

}  // namespace eyesim::detail
