#include "eyesim/engine/statics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "eyesim/engine/errors.hpp"

namespace eyesim {

void evaluate_statics(const EyeModel& eye, const MuscleActivations& a, const FickAngles& q,
                      bool with_hessian, StaticsEvaluation& out) {
  OrientationJet jet;
  compute_orientation_jet(eye.side, q, with_hessian, jet);
  out.R_OE = jet.R;
  out.tissue = compute_orbital_tissue(eye, q, jet.R);
  out.gradient = out.tissue.dU_dq;
  out.hessian = with_hessian ? out.tissue.d2U_dq2 : Mat3::Zero();
  out.torque_O = out.tissue.torque_O;
  for (Muscle m : kAllMuscles) {
    MuscleState& ms = out.muscles[m];
    ms.activation = a[m];
    compute_muscle_path(eye.muscles[m], eye.globe_radius, jet, with_hessian, ms.path);
    ms.tension = compute_muscle_tension(eye.muscles[m], ms.path.length, a[m]);
    const double T = ms.tension.tension;
    // Muscle potential U_m(L) with dU_m/dL = T(L): ∂U/∂q = T·∂L/∂q.
    out.gradient += T * ms.path.dlength_dq;
    out.torque_O += T * ms.path.moment_arm_O;
    if (with_hessian) {
      out.hessian += ms.tension.dtension_dlength * (ms.path.dlength_dq * ms.path.dlength_dq.transpose()) +
                     T * ms.path.d2length_dq2;
    }
  }
}

namespace {

void check_activations(const MuscleActivations& a) {
  for (Muscle m : kAllMuscles) {
    const double x = a[m];
    if (!(x >= 0.0 && x <= 1.0)) {
      throw InputError(std::string("activation.") + std::string(muscle_name(m)),
                       "must be in [0, 1], got " + std::to_string(x));
    }
  }
}

Vec3 to_vec(const FickAngles& q) { return {q.h, q.v, q.t}; }
FickAngles to_fick(const Vec3& x) { return {x[0], x[1], x[2]}; }

}  // namespace

EquilibriumResult solve_equilibrium(const EyeModel& eye, const MuscleActivations& a,
                                    const EquilibriumOptions& opt, const FickAngles* guess) {
  check_activations(a);
  EquilibriumResult res;
  Vec3 x = guess ? to_vec(*guess) : Vec3::Zero();
  StaticsEvaluation ev;
  evaluate_statics(eye, a, to_fick(x), true, ev);
  double merit = ev.gradient.squaredNorm();
  res.status = EquilibriumStatus::MaxIterations;
  int it = 0;
  for (; it < opt.max_iterations; ++it) {
    if (ev.torque_O.norm() <= opt.tolerance) {
      res.status = EquilibriumStatus::Converged;
      break;
    }
    // Newton step on G(x) = ∂V/∂x = 0. The 3×3 Hessian is symmetric; LU with full pivoting
    // copes with an indefinite one. If it is singular, Levenberg damping makes it solvable.
    Vec3 step;
    const Eigen::FullPivLU<Mat3> lu(ev.hessian);
    if (lu.isInvertible()) {
      step = -lu.solve(ev.gradient);
    } else {
      const double mu = 1e-6 + 1e-3 * ev.hessian.norm();
      step = -(ev.hessian + mu * Mat3::Identity()).ldlt().solve(ev.gradient);
    }
    const double biggest = step.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step) step *= opt.max_step / biggest;
    // Backtracking: the Newton direction decreases |G|² whenever H is non-singular.
    double lambda = 1.0;
    bool accepted = false;
    StaticsEvaluation trial;
    for (int ls = 0; ls < 40; ++ls) {
      const Vec3 xt = x + lambda * step;
      evaluate_statics(eye, a, to_fick(xt), true, trial);
      const double mt = trial.gradient.squaredNorm();
      if (std::isfinite(mt) && mt < (1.0 - 1e-4 * lambda) * merit) {
        x = xt;
        ev = trial;
        merit = mt;
        accepted = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!accepted) {
      // At round-off level no step can reduce the residual further; accept that as converged
      // only if the torque is within 100× the tolerance.
      res.status = ev.torque_O.norm() <= 100 * opt.tolerance ? EquilibriumStatus::Converged
                                                             : EquilibriumStatus::LineSearchFailed;
      break;
    }
    if (x.cwiseAbs().maxCoeff() > opt.max_angle) {
      res.status = EquilibriumStatus::OutOfRange;
      ++it;
      break;
    }
  }
  if (it == opt.max_iterations && ev.torque_O.norm() <= opt.tolerance)
    res.status = EquilibriumStatus::Converged;

  res.iterations = it;
  res.pose = to_fick(x);
  res.R_OE = ev.R_OE;
  res.gaze = compute_gaze_direction(ev.R_OE);
  res.residual_torque_O = ev.torque_O;
  res.residual = ev.torque_O.norm();
  res.muscles = ev.muscles;
  res.tissue = ev.tissue;
  res.stable = Eigen::LLT<Mat3>(ev.hessian).info() == Eigen::Success;
  return res;
}

}  // namespace eyesim
