#pragma once
/// Static equilibrium of one eye (docs/model.md §Statics).
#include <string_view>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/orbital_tissue.hpp"

namespace eyesim {

enum class EquilibriumStatus {
  Converged,         ///< |residual torque| <= tolerance
  MaxIterations,     ///< iteration cap reached; pose is the last iterate
  LineSearchFailed,  ///< no step reduced the residual (flat or ill-posed); last iterate
  OutOfRange,        ///< the iterates left the solver's range (|h|, |v| or |t| > max_angle)
};
constexpr std::string_view status_name(EquilibriumStatus s) {
  switch (s) {
    case EquilibriumStatus::Converged: return "converged";
    case EquilibriumStatus::MaxIterations: return "max_iterations";
    case EquilibriumStatus::LineSearchFailed: return "line_search_failed";
    case EquilibriumStatus::OutOfRange: return "out_of_range";
  }
  return "unknown";
}

/// Solver settings with documented defaults (no globals).
struct EquilibriumOptions {
  double tolerance = 1e-10;   ///< on |residual torque| [N·m]; ~1e-8 rad of pose error
  int max_iterations = 60;
  double max_step = 0.3;      ///< largest Newton step per angle [rad]
  double max_angle = 1.4;     ///< iterates beyond ±80° in any Fick angle stop the solve [rad]
};

/// Per-muscle state at the solution (all SI; moment arm in O, which has H's axes).
struct MuscleState {
  double activation = 0;
  MusclePath path;
  MuscleTension tension;
};

struct EquilibriumResult {
  EquilibriumStatus status = EquilibriumStatus::MaxIterations;
  FickAngles pose;                  ///< anatomical Fick angles [rad]
  Mat3 R_OE = Mat3::Identity();     ///< orientation of the eye in its orbit frame
  GazeDirection gaze;               ///< line of sight in H [rad]
  Vec3 residual_torque_O = Vec3::Zero();  ///< Σ muscle torques + tissue torque [N·m], in O
  double residual = 0;              ///< |residual_torque_O| [N·m]
  int iterations = 0;
  bool stable = false;              ///< potential-energy Hessian positive definite at the pose
  /// ∂²V/∂q² at `pose` [N·m/rad²], StaticsEvaluation::hessian of the solver's last evaluation (bit
  /// for bit evaluate_statics(eye, a, pose, true)); for coordinated pulleys the symmetric display
  /// analogue evaluate_statics gives there (not the Jacobian of their generalized force).
  Mat3 hessian = Mat3::Zero();
  PerMuscle<MuscleState> muscles;
  OrbitalTissueLoad tissue;
  bool converged() const { return status == EquilibriumStatus::Converged; }
};

/// Orientation at which the six muscle moments and the orbital-tissue moment about the globe
/// centre sum to zero, activations held fixed and velocities zero (f_V = 1).
/// a: activations in [0, burst_reserve] (not clamped to the caps: statics answers "what would
///    this innervation do"; above 1 only a burst's tetanic reserve, eye_model.hpp); a value outside
///    or NaN throws InputError naming the muscle.
/// guess: starting pose (warm start); primary position if null.
/// Method: at fixed activations and zero velocity every force is conservative, so the
/// equilibrium is a minimum of the potential energy V(q) (muscles + tissue) in Fick angles q.
/// Newton with the exact analytic Hessian, made positive definite where it is not (eigenvalues
/// replaced by their magnitudes), Armijo backtracking on V, step clamp; it converges to a stable
/// equilibrium. Non-convergence is a status, never a throw; the result then holds the last iterate.
/// Reads only its arguments; thread-safe; no heap allocation.
EquilibriumResult solve_equilibrium(const EyeModel& eye, const MuscleActivations& a,
                                    const EquilibriumOptions& options = {},
                                    const FickAngles* guess = nullptr);

/// The same for eye `side` of a binocular model.
inline EquilibriumResult solve_equilibrium(const OculomotorModel& model, Side side,
                                           const MuscleActivations& a,
                                           const EquilibriumOptions& options = {},
                                           const FickAngles* guess = nullptr) {
  return solve_equilibrium(model.eye(side), a, options, guess);
}

/// Net generalized force G = ∂V/∂q [N·m/rad] (V = muscle + tissue potential) and its Jacobian at
/// pose q, plus the per-muscle states; exposed for tests and for the innervation solver.
struct StaticsEvaluation {
  double potential = 0;            ///< V [J]: muscle elastic potentials + tissue potential
  Vec3 gradient = Vec3::Zero();    ///< ∂V/∂q = -(generalized force)
  Mat3 hessian = Mat3::Zero();     ///< ∂²V/∂q²
  Vec3 torque_O = Vec3::Zero();    ///< net torque on the globe [N·m], in O
  Mat3 R_OE = Mat3::Identity();
  PerMuscle<MuscleState> muscles;
  OrbitalTissueLoad tissue;
};
void evaluate_statics(const EyeModel& eye, const MuscleActivations& a, const FickAngles& q,
                      bool with_hessian, StaticsEvaluation& out);

}  // namespace eyesim
