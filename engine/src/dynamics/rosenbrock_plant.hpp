#pragma once
// A native integrator of the same plant equations Simbody integrates (private to the engine).
//
// Why it exists: Debian's Simbody spends ~60 µs of bookkeeping per step (its debug build), 40× the
// cost of our force evaluation, which puts the speed goals out of reach (docs/benchmarks.md).
// The globe is a sphere (I·ω̇ = τ: no gyroscopic term) and the two eyes do not interact, so each eye
// is a 12-state ODE  x = (q_Fick, ω_O, a):
//   q̇ = J(q)⁻¹ ω,   ω̇ = τ(q, ω, a)/I,   ȧ = (u(t) − a)/τ(a, u)
// with τ from compute_plant_torque and ȧ from compute_activation_rate — the functions the Simbody
// plant calls. The plant is stiff (viscous modes of tens of µs), so the method is the linearly
// implicit two-stage Rosenbrock–W method ROS2 (Verwer, Spee, Blom, Hundsdorfer 1999, SIAM J. Sci.
// Comput. 20:1456), L-stable and of order 2 for any approximation W of the Jacobian. That last
// property lets a finite-difference Jacobian be reused over many steps. Error control: the embedded
// first-order solution x + h·k₁, per component scaled tolerances, per eye step sizes.
// Simbody remains the solver of record: tests compare the two (docs/model.md §Dynamics).
#include <functional>
#include <vector>

#include "eyesim/engine/dynamics.hpp"

namespace eyesim::detail {

struct RosenbrockSetup {
  std::vector<const EyeModel*> eyes;          // the simulated eyes
  std::vector<FickAngles> q_start;            // [rad], at rest
  std::vector<MuscleActivations> a_start;
  // Excitations of eye e at time t, already clamped to [0, max_dynamic_activation] per muscle.
  std::function<void(double t, int e, MuscleActivations& u)> excitation;
  bool damped = true;
  bool frozen_activations = false;
  bool prescribed_activations = false;  // `excitation` gives a(t) itself: activations are not integrated
  double accuracy = 1e-4;   // relative tolerance; absolute ones scale with it (rosenbrock_plant.cpp)
  double max_step = 2e-3;   // [s]
};

class RosenbrockPlant {
 public:
  explicit RosenbrockPlant(RosenbrockSetup setup);
  ~RosenbrockPlant();
  RosenbrockPlant(const RosenbrockPlant&) = delete;
  RosenbrockPlant& operator=(const RosenbrockPlant&) = delete;

  // Integrates until every eye has passed t; the state at t is then read from the last step's
  // cubic Hermite interpolant (3rd order, uses ẋ at both ends), so output times do not cut steps.
  // Returns false (time() = last good time) if a step size collapsed or the state went non-finite.
  bool advance_to(double t);
  // The excitation changes from time() on: each eye is put back at its interpolated state at
  // time() (undoing the part of its last step beyond it) and continues from there.
  void input_changed();
  double time() const;
  int steps_taken() const;    // accepted steps, summed over the eyes
  int jacobians_computed() const;
  void read(int e, FickAngles& q, Vec3& w_OE_O, MuscleActivations& a) const;
  // The (damped) plant torque of eye e at time(): cached when a step ended there, else evaluated.
  PlantTorque torque(int e) const;

  struct EyeState;  // rosenbrock_plant.cpp

 private:
  std::vector<EyeState> eyes_;
  RosenbrockSetup setup_;
  double time_ = 0;
  bool ok_ = true;
  bool step(EyeState& s);
  double step_size(const EyeState& s) const;
  void evaluate(const EyeState& s, double t, const double* x, double* f, PlantTorque* pt,
                MuscleActivations* u) const;
  void refresh_jacobian(EyeState& s);
  void update_activation_columns(EyeState& s);
  void state_at(const EyeState& s, double t, double* x) const;
};

}  // namespace eyesim::detail
