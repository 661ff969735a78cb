#pragma once
/// Minimum-effort innervation: the inverse of statics (docs/model.md §Innervation). Given a target
/// pose, the activations in [0, cap] that hold the eye there with least effort:
///
///     minimise  f(a)   subject to   A(q)·a + b(q) = 0,   0 <= a_i <= cap_i,
///
/// where A(q)·a + b(q) is the net torque on the globe at the fixed pose q (column i of A is
/// F_max,i·f_L,i·m_i, b the passive muscle and tissue torques), linear in a at zero velocity.
///
/// Two solvers answer it. `Ipopt` (C++ TNLP, the solver of record; ~4–8 ms a solve on Debian's
/// Ipopt 3.11) handles every objective. `ActiveSet` (exact dual active-set / semismooth-Newton QP,
/// ~10 µs) handles the quadratic objectives and is what the clinic uses; tests check it against
/// Ipopt over the ±40° field. `Auto` = ActiveSet for quadratic objectives, Ipopt for metabolic.
#include <optional>
#include <string>
#include <string_view>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"
#include "eyesim/engine/frames.hpp"

namespace eyesim {

enum class InnervationObjective {
  Effort,     ///< Σ a_i²  (default)
  Weighted,   ///< Σ w_i·a_i²
  Tonic,      ///< Σ (a_i − a0)²: effort measured about a tonic level a0 (co-contraction)
  Metabolic,  ///< Σ Umberger static heat rate (smoothed A^0.6, no floor), W
};
std::string_view objective_name(InnervationObjective o);
std::optional<InnervationObjective> objective_from_name(std::string_view name);

enum class InnervationSolver { Auto, ActiveSet, Ipopt };

enum class InnervationStatus {
  Solved,        ///< activations within the caps hold the target exactly
  Unreachable,   ///< no admissible activations hold the target; `pose` is the nearest reachable
  SolverFailed,  ///< the solver stopped without an answer (`solver_status` says why)
};
std::string_view status_name(InnervationStatus s);

/// How the torsion of a 2-D gaze target is chosen.
enum class TorsionRule {
  Listing,  ///< Listing's law (frames.hpp compute_listing_torsion)
  Free,     ///< whatever torsion minimises the objective with the mechanics
  Fixed,    ///< a given Fick torsion
};

struct InnervationOptions {
  InnervationObjective objective = InnervationObjective::Effort;
  InnervationSolver solver = InnervationSolver::Auto;
  PerMuscle<double> weights = {{1, 1, 1, 1, 1, 1}};  ///< w_i for Weighted, > 0
  /// a0 for Tonic. 0.1 is the clinic's calibrated value: horizontal recti then carry ~11 g in
  /// primary position and ~12 g 15° out of their field (Collins 1975: 8–20 g, 8–12 g);
  /// docs/model.md §Innervation.
  double tonic_level = 0.1;
  double tolerance = 1e-12;        ///< |torque residual| [N·m] the answer must meet (Ipopt: 1e-10)
  /// Optional warm start (a neighbouring solution) for Ipopt. ActiveSet does not need one: it
  /// converges in 2–8 Newton steps from zero multipliers.
  const MuscleActivations* warm_start = nullptr;
  bool find_nearest_if_unreachable = true;
  double free_torsion_range = 0.5;  ///< search interval ±range [rad] for TorsionRule::Free
  /// Whether the result carries InnervationResult::metabolic_rate (the Umberger static rate of the
  /// answer). false: it is left 0 and its cost skipped (~8 % of a Hess chart); the activations,
  /// tensions, status and every other field are bit for bit the same. Only the Hess procedure,
  /// which never reads the rate, turns it off.
  bool compute_metabolic_rate = true;
};

struct InnervationResult {
  InnervationStatus status = InnervationStatus::SolverFailed;
  FickAngles target;               ///< the requested pose [rad]
  FickAngles pose;                 ///< the pose held: = target when Solved; nearest reachable otherwise
  MuscleActivations activations;   ///< the answer, within [0, cap]
  PerMuscle<double> tensions{};    ///< [N] at `pose`
  double residual = 0;             ///< |net torque| at `pose` [N·m]
  double objective = 0;            ///< value of the objective
  double metabolic_rate = 0;       ///< Umberger static rate, all six muscles [W]; 0 unless options.compute_metabolic_rate
  int iterations = 0;
  std::string solver;              ///< "active-set" or "ipopt"
  std::string solver_status;       ///< e.g. "Solve_Succeeded"
  /// For Unreachable: fraction s in [0, 1) of the way from primary position to the target (along
  /// the straight line in Fick angles) at which `pose` lies; 1 when Solved.
  double reach_fraction = 1;
  bool has_nearest = false;        ///< Unreachable: a nearest reachable pose was found
  double solve_seconds = 0;        ///< wall time of this call [s]
  bool solved() const { return status == InnervationStatus::Solved; }
};

/// The clinic's innervation law (DESIGN.md §3, docs/model.md §Innervation): the Tonic objective,
/// effort measured about a0 = 0.1 (co-contraction: ~11 g per horizontal rectus in primary position),
/// solved by the active-set QP. Every clinical use — the Hess procedure, a patient's primary command,
/// the dynamics' gaze commands and saccades, the main sequence — takes it from here; 2-D gaze targets
/// use it with Listing torsion.
InnervationOptions clinic_innervation_law();

/// Minimum-effort innervation of `eye` at the fixed pose `target` (Fick angles, rad).
/// Unreachable targets: status Unreachable, and (if options.find_nearest_if_unreachable) the
/// nearest reachable pose along the straight path in Fick angles from primary position to the
/// target — the most eccentric reachable point of the movement towards it — with its innervation
/// (bisection to 0.01°). Throws InputError for bad options, naming the field ("weights.LR",
/// "tonic_level", "tolerance", "solver" for ActiveSet with the metabolic objective).
/// Threads: safe to call from many threads at once (reads only `eye` and `options`). The ActiveSet
/// solver runs fully in parallel; Ipopt solves (the metabolic objective, or solver = Ipopt) are
/// serialised by one process-wide mutex — Debian's Ipopt links the sequential MUMPS, whose global
/// Fortran state crashes under concurrent solves — so concurrent Ipopt calls wait for each other
/// (each thread still keeps its own IpoptApplication).
InnervationResult min_effort_innervation(const EyeModel& eye, const FickAngles& target,
                                         const InnervationOptions& options = {});
inline InnervationResult min_effort_innervation(const OculomotorModel& model, Side side, const FickAngles& target,
                                                const InnervationOptions& options = {}) {
  return min_effort_innervation(model.eye(side), target, options);
}

/// The same for a gaze direction in the head frame (az, el; rad), torsion by `rule`
/// (`fixed_torsion` [rad] for TorsionRule::Fixed). For Free the torsion is found by a bounded
/// Brent search of the objective's minimum over t in ±options.free_torsion_range.
InnervationResult innervate_gaze(const EyeModel& eye, const GazeDirection& gaze, TorsionRule rule,
                                 const InnervationOptions& options = {}, double fixed_torsion = 0);

/// The torque balance at a fixed pose: net torque [N·m, in O] = A·a + b. Exposed for tests.
struct TorqueBalance {
  Eigen::Matrix<double, 3, kNumMuscles> A;
  Vec3 b;
  PerMuscle<double> passive_tension{};      ///< F_max·f_PE [N]
  PerMuscle<double> active_tension_per_a{}; ///< F_max·f_L [N] per unit activation
  PerMuscle<double> norm_fiber_length{};
};
TorqueBalance compute_torque_balance(const EyeModel& eye, const FickAngles& q);

/// Static metabolic rate [W] of holding activations a at pose q (all six muscles).
double compute_static_metabolic_rate(const EyeModel& eye, const FickAngles& q, const MuscleActivations& a);

}  // namespace eyesim
