#include "eyesim/engine/statics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>

#include "eyesim/engine/active_pulley.hpp"
#include "eyesim/engine/errors.hpp"
#include "statics_moving_pulleys.hpp"

namespace eyesim {

void evaluate_statics(const EyeModel& eye, const MuscleActivations& a, const FickAngles& q,
                      bool with_hessian, StaticsEvaluation& out) {
  OrientationJet jet;
  compute_orientation_jet(eye.side, q, with_hessian, jet);
  out.R_OE = jet.R;
  out.tissue = compute_orbital_tissue(eye, q, jet.R);
  out.potential = out.tissue.potential;
  out.gradient = out.tissue.dU_dq;
  out.hessian = with_hessian ? out.tissue.d2U_dq2 : Mat3::Zero();
  out.torque_O = out.tissue.torque_O;
  Mat3 J;
  bool J_ready = false;
  for (Muscle m : kAllMuscles) {
    MuscleState& ms = out.muscles[m];
    ms.activation = a[m];
    compute_muscle_path(eye.muscles[m], eye.globe_radius, jet, with_hessian, ms.path);
    ms.tension = compute_muscle_tension(eye.muscles[m], ms.path.length, a[m]);
    const double T = ms.tension.tension;
    out.potential += ms.tension.potential;
    out.torque_O += T * ms.path.moment_arm_O;
    if (eye.muscles[m].coordinated_pulley) {
      // A moving pulley (active_pulley.hpp): the generalised force is −Jᵀ·T·m, not T·∂L/∂q (the
      // orbital layer does the work on the pulley), and V is not a potential of it. The Hessian
      // term is the symmetric conservative analogue (for display; solve_equilibrium does not use it).
      if (!J_ready) {
        J = compute_angular_velocity_jacobian(eye.side, q);
        J_ready = true;
      }
      const Vec3 g = -(J.transpose() * ms.path.moment_arm_O);
      out.gradient += T * g;
      if (with_hessian)
        out.hessian += ms.tension.dtension_dlength * (g * ms.path.dlength_dq.transpose()) + T * ms.path.d2length_dq2;
      continue;
    }
    // Muscle potential U_m(L) with dU_m/dL = T(L): ∂U/∂q = T·∂L/∂q.
    out.gradient += T * ms.path.dlength_dq;
    if (with_hessian) {
      out.hessian += ms.tension.dtension_dlength * (ms.path.dlength_dq * ms.path.dlength_dq.transpose()) +
                     T * ms.path.d2length_dq2;
    }
  }
}

namespace {

// Up to the muscle's tetanic force (burst_reserve; 1 for OpenSim models), not its cap.
void check_activations(const EyeModel& eye, const MuscleActivations& a) {
  for (Muscle m : kAllMuscles) {
    const double x = a[m], top = eye.muscles[m].burst_reserve;
    if (!(x >= 0.0 && x <= top)) {
      char bound[32];
      std::snprintf(bound, sizeof bound, "%g", top);
      throw InputError(std::string("activation.") + std::string(muscle_name(m)),
                       std::string("must be in [0, ") + bound + "], got " + std::to_string(x));
    }
  }
}

// The modified Newton step −H̃⁻¹·G: H = Σ λ_i v_i v_iᵀ with each λ_i replaced by max(|λ_i|, δ),
// δ = 1e-8 + 1e-6·max|λ|, so the step is a descent direction of V even where H is indefinite.
// Where every λ_i >= δ that is the Newton step −H⁻¹·G, solved by Cholesky (most steps: the eye
// near an equilibrium is stable). The test needs no eigenvalues: for H > 0,
// λ_min >= det H / ‖H‖_F² and max|λ| <= ‖H‖_F, so det H >= (1e-8 + 1e-6·‖H‖_F)·‖H‖_F² implies it.
// Otherwise the eigendecomposition. The two agree to rounding (~1e-16 relative).
Vec3 newton_step(const Mat3& H, const Vec3& G) {
  const Eigen::LLT<Mat3> llt(H);
  const double fro = H.norm();
  if (llt.info() == Eigen::Success && H.determinant() >= (1e-8 + 1e-6 * fro) * fro * fro) return -llt.solve(G);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(H);
  const Vec3 lam = eig.eigenvalues();
  const double delta = 1e-8 + 1e-6 * lam.cwiseAbs().maxCoeff();
  Vec3 step = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = eig.eigenvectors().col(i);
    step -= v * (v.dot(G) / std::max(std::abs(lam[i]), delta));
  }
  return step;
}

Vec3 to_vec(const FickAngles& q) { return {q.h, q.v, q.t}; }
FickAngles to_fick(const Vec3& x) { return {x[0], x[1], x[2]}; }

}  // namespace

EquilibriumResult solve_equilibrium(const EyeModel& eye, const MuscleActivations& a,
                                    const EquilibriumOptions& opt, const FickAngles* guess) {
  check_activations(eye, a);
  if (has_coordinated_pulleys(eye)) return detail::solve_equilibrium_moving_pulleys(eye, a, opt, guess);
  EquilibriumResult res;
  Vec3 x = guess ? to_vec(*guess) : Vec3::Zero();
  StaticsEvaluation ev, trial;
  evaluate_statics(eye, a, to_fick(x), true, ev);
  res.status = EquilibriumStatus::MaxIterations;
  int it = 0;
  for (;; ++it) {
    if (ev.torque_O.norm() <= opt.tolerance) {
      res.status = EquilibriumStatus::Converged;
      break;
    }
    if (it == opt.max_iterations) break;
    Vec3 step = newton_step(ev.hessian, ev.gradient);
    const double biggest = step.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step) step *= opt.max_step / biggest;
    const double slope = ev.gradient.dot(step);  // < 0
    // Armijo on V while its decrease is resolvable; at round-off level of V fall back to
    // requiring a smaller gradient (Newton's last steps change V by ~|G|²/H ≈ 1e-18 J).
    const bool use_energy = -slope > 1e-13 * (std::abs(ev.potential) + 1e-15);
    double lambda = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      const Vec3 xt = x + lambda * step;
      evaluate_statics(eye, a, to_fick(xt), true, trial);
      const bool ok = use_energy ? trial.potential <= ev.potential + 1e-4 * lambda * slope
                                 : trial.gradient.norm() < ev.gradient.norm();
      if (ok && std::isfinite(trial.potential)) {
        x = xt;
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
  res.iterations = it;
  res.pose = to_fick(x);
  res.R_OE = ev.R_OE;
  res.gaze = compute_gaze_direction(ev.R_OE);
  res.residual_torque_O = ev.torque_O;
  res.residual = ev.torque_O.norm();
  res.muscles = ev.muscles;
  res.tissue = ev.tissue;
  res.hessian = ev.hessian;
  res.stable = Eigen::LLT<Mat3>(ev.hessian).info() == Eigen::Success;
  return res;
}

}  // namespace eyesim
