#pragma once
/// Forward dynamics of both eyes (docs/model.md §Dynamics). Each globe is a rigid sphere on a
/// Simbody Gimbal mobilizer whose three angles are the Fick angles; a Force::Custom applies the six
/// muscle tensions (force–velocity active) and the orbital-tissue torque (linear + cubic + viscous);
/// activations follow ȧ = (u − a)/τ(a, u) as continuous states. Simbody stays behind this header.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// Excitations u(t) of both eyes' muscles, dimensionless in units of F_max (the model's fixation
/// scale: the clinic's innervation stays in [0, 1]), clamped per muscle to [0,
/// max_dynamic_activation] when used — up to burst_reserve · activation_cap, 2.145 in the default
/// model: a saccadic burst's tetanic reserve (eye_model.hpp); 1 for OpenSim models.
using ExcitationFunction = std::function<void(double t, MuscleActivations& right, MuscleActivations& left)>;

/// Net torque on one globe and what it is made of, at a pose, angular velocity and activations.
struct PlantTorque {
  Vec3 torque_O = Vec3::Zero();        ///< muscles + tissue elastic + tissue viscous [N·m], in O
  Vec3 qdot = Vec3::Zero();            ///< Fick angle rates J⁻¹ω [rad/s] (computed for the path speeds)
  PerMuscle<double> tension{};         ///< [N]
  PerMuscle<double> lengthening_speed{};  ///< dL/dt [m/s], negative = shortening
  PerMuscle<double> norm_fiber_length{};
  PerMuscle<double> active_force{};    ///< F_max·k_a·a·f_L·f_V [N]
  PerMuscle<double> active_force_length{};  ///< f_L at norm_fiber_length
  PerMuscle<Vec3> moment_arm_O{};      ///< torque per unit tension [m], in O
  PerMuscle<double> dtension_dactivation{};  ///< ∂T/∂a [N] (0 where a is clamped, and for an elastic tendon)
  PerMuscle<double> fiber_velocity{};  ///< [m/s]: = lengthening_speed with a rigid tendon, l̇_M with an elastic one
};
/// Pure function (no Simbody): w_OE_O is the angular velocity [rad/s] in O. `damped` = false
/// drops the velocity-dependent forces (force–velocity, tissue viscosity): the conservative plant
/// used for the energy check.
PlantTorque compute_plant_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w_OE_O,
                                 const MuscleActivations& a, bool damped = true);
/// The same with the fibre lengths [m] of the muscles with an elastic tendon (ignored for rigid
/// ones; nullptr: each at rest, compute_static_fiber_length). Throws std::invalid_argument for an
/// elastic tendon with damped = false.
PlantTorque compute_plant_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w_OE_O,
                                 const MuscleActivations& a, const PerMuscle<double>* fiber_length, bool damped);
/// Whether any muscle of `eye` has an elastic tendon (then only the ROS2 integrator simulates it).
bool has_elastic_tendon(const EyeModel& eye);

/// Potential energy [J] of the conservative plant (muscle elastic potentials at fixed activations +
/// tissue), the counterpart of compute_plant_torque(..., damped = false).
double compute_plant_potential(const EyeModel& eye, const FickAngles& q, const MuscleActivations& a);

/// Activation dynamics (Winters 1995 / OpenSim first-order) of muscle `m`: ȧ = (u − a)/τ,
/// τ = τ_act·(0.5 + 1.5â) when u > a, τ_deact/(0.5 + 1.5â) otherwise, with â = a/burst_reserve
/// the fraction of the tetanic force (OpenSim's activation). u and a are clamped to
/// [0, max_dynamic_activation] (the muscle's burst_reserve · activation_cap; 1 for OpenSim models).
double compute_activation_rate(const EyeModel& eye, Muscle m, double u, double a);
/// ∂ȧ/∂a of compute_activation_rate at fixed u [1/s] (one-sided where a is clamped: 0 outside
/// [0, max_dynamic_activation]).
double compute_activation_rate_derivative(const EyeModel& eye, Muscle m, double u, double a);

/// Simbody's Runge–Kutta–Merson, semi-explicit Euler 2 and CPodes BDF; or the engine's own
/// Rosenbrock–W (ROS2) integrator of the same equations (engine/src/dynamics/rosenbrock_plant.hpp).
enum class IntegratorKind { RungeKuttaMerson, SemiExplicitEuler2, CPodes, Rosenbrock };
std::string_view integrator_name(IntegratorKind k);
/// The accuracy each integrator was validated at: 3e-3 for ROS2, 1e-4 for Simbody's.
double default_accuracy(IntegratorKind k);
/// [s]: 5 ms for ROS2 (its dense output decouples steps from output times), 2 ms for Simbody's.
double default_max_step(IntegratorKind k);

struct SimulationOptions {
  /// The engine's ROS2 by default: against a tight Runge–Kutta–Merson reference it keeps a 10°
  /// saccade within 0.012° and 2.5 °/s at 10× the speed of CPodes (docs/model.md §Dynamics).
  /// Simbody's integrators stay available as the solvers of record.
  IntegratorKind integrator = IntegratorKind::Rosenbrock;
  /// Integrator relative accuracy; unset = the integrator's default (default_accuracy).
  std::optional<double> accuracy;
  /// Largest step [s]; unset = the integrator's default (default_max_step).
  std::optional<double> max_step;
  bool simulate_right = true, simulate_left = true;
  bool damped = true;          ///< false: no force–velocity, no tissue viscosity (energy check)
  bool frozen_activations = false;  ///< true: activations stay at their initial values
  /// Start here (at rest) instead of at the equilibrium of the initial excitations.
  std::optional<FickAngles> initial_pose_right, initial_pose_left;
  /// Start with these activations instead of the excitations at t = 0 (e.g. a replayed OpenSim
  /// run that starts from its own initial state). The pose is still the equilibrium of the
  /// initial excitations unless initial_pose_* is given.
  std::optional<MuscleActivations> initial_activation_right, initial_activation_left;
  /// The excitation function gives the activations themselves: no activation dynamics (OpenSim's
  /// "prescribed activations", the mechanics alone). ROS2 only: Simbody's plant carries the
  /// activations as states (check_simulation_options).
  bool prescribed_activations = false;
};

/// The integrator accuracies Simulation accepts (SimulationOptions::accuracy).
inline constexpr double kMinAccuracy = 1e-9, kMaxAccuracy = 1e-2;

/// The preconditions of Simulation on its options, for callers that want them checked before any
/// other work (Simulation's constructor checks them too). Throws InputError naming the field:
/// "accuracy" outside [kMinAccuracy, kMaxAccuracy]; "max_step" outside [1e-9, 1] s; "integrator" when a
/// simulated eye has an elastic tendon and the integrator is not ROS2; "prescribed_activations"
/// with an integrator other than ROS2.
void check_simulation_options(const EyeModel& right, const EyeModel& left, const SimulationOptions& options);

/// One eye at one instant.
struct EyeSample {
  FickAngles pose;                 ///< [rad]
  Vec3 w_OE_O = Vec3::Zero();      ///< [rad/s]
  MuscleActivations activation{};
  MuscleActivations excitation{};
  PerMuscle<double> tension{};     ///< [N]
  double metabolic_rate = 0;       ///< Umberger, six muscles [W]
};
struct TrajectorySample {
  double time = 0;  ///< [s]
  EyeSample right, left;
};

/// A running binocular simulation: create it (the plant starts settled at the equilibrium of the
/// excitations at t = 0: activations = excitations, velocities 0), then advance and read. The
/// constructor throws InputError for bad options (check_simulation_options). Each
/// eye has its own model, so a patient's eye can move beside a healthy one. Not thread-safe
/// itself; separate Simulations share nothing.
class Simulation {
 public:
  Simulation(const EyeModel& right, const EyeModel& left, ExcitationFunction excitation,
             const SimulationOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Replaces the excitation input from the current time on.
  void set_excitation(ExcitationFunction excitation);
  /// Integrates to time t [s] (> time()). Returns false, with time() the last good time, if the
  /// integrator failed.
  bool advance_to(double t);
  double time() const;
  TrajectorySample sample() const;
  int steps_taken() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs from 0 to `duration` [s] and samples at `rate` [Hz] (first sample at t = 0).
/// `failed_at` (optional) receives the time of an integrator failure (then the trajectory ends there).
std::vector<TrajectorySample> simulate(const EyeModel& right, const EyeModel& left, const ExcitationFunction& u,
                                       double duration, double rate, const SimulationOptions& options = {},
                                       double* failed_at = nullptr);

}  // namespace eyesim
