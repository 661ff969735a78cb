#include <algorithm>
#include <stdexcept>
#include <Eigen/LU>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/orbital_tissue.hpp"
#include "eyesim/engine/statics.hpp"

namespace eyesim {

PlantTorque compute_plant_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w, const MuscleActivations& a,
                                 bool damped) {
  return compute_plant_torque(eye, q, w, a, nullptr, damped);
}

bool has_elastic_tendon(const EyeModel& eye) {
  for (Muscle m : kAllMuscles)
    if (!eye.muscles[m].rigid_tendon) return true;
  return false;
}

PlantTorque compute_plant_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w, const MuscleActivations& a,
                                 const PerMuscle<double>* fiber_length, bool damped) {
  PlantTorque out;
  OrientationJet jet;
  compute_orientation_jet(eye.side, q, false, jet);
  const Vec3 qdot = compute_angular_velocity_jacobian(eye.side, q).inverse() * w;
  out.qdot = qdot;
  const OrbitalTissueLoad tissue = compute_orbital_tissue(eye, q, jet.R);
  out.torque_O = tissue.torque_O + (damped ? compute_tissue_damping_torque(eye, q, w) : Vec3::Zero());
  for (Muscle m : kAllMuscles) {
    MusclePath path;
    compute_muscle_path(eye.muscles[m], eye.globe_radius, jet, false, path);
    const double speed = path.dlength_dq.dot(qdot);
    const double a_max = max_dynamic_activation(eye.muscles[m]);
    const double act = std::clamp(a[m], 0.0, a_max);
    out.moment_arm_O[m] = path.moment_arm_O;
    out.lengthening_speed[m] = speed;
    if (!eye.muscles[m].rigid_tendon) {
      // Elastic tendon: the tension is the tendon's, set by the fibre-length state (at rest if none
      // is given); it does not depend on the activation directly.
      if (!damped) throw std::invalid_argument("an elastic tendon needs the damped plant (its fibre velocity comes from f_V and damping)");
      const double lm = fiber_length ? (*fiber_length)[m] : compute_static_fiber_length(eye.muscles[m], path.length, act);
      const ElasticTendonMuscle e = compute_elastic_tendon_muscle(eye.muscles[m], path.length, lm, act);
      out.tension[m] = e.tension;
      out.fiber_velocity[m] = e.fiber_velocity;
      out.norm_fiber_length[m] = e.norm_fiber_length;
      out.active_force_length[m] = e.active_force_length;
      out.active_force[m] = e.active_force;
      out.torque_O += e.tension * path.moment_arm_O;
      continue;
    }
    const MuscleTension t = compute_muscle_tension(eye.muscles[m], path.length, act, damped ? speed : 0.0, false);
    out.fiber_velocity[m] = speed;
    out.tension[m] = t.tension;
    out.norm_fiber_length[m] = t.norm_fiber_length;
    out.active_force_length[m] = t.active_force_length;
    out.active_force[m] = eye.muscles[m].max_isometric_force * eye.muscles[m].active_force_scale * act *
                          t.active_force_length * t.force_velocity;
    out.dtension_dactivation[m] = (a[m] > 0.0 && a[m] < a_max) ? t.dtension_dactivation : 0.0;
    out.torque_O += t.tension * path.moment_arm_O;
  }
  return out;
}

double compute_plant_potential(const EyeModel& eye, const FickAngles& q, const MuscleActivations& a) {
  StaticsEvaluation ev;
  MuscleActivations clamped;
  for (Muscle m : kAllMuscles) clamped[m] = std::clamp(a[m], 0.0, max_dynamic_activation(eye.muscles[m]));
  evaluate_statics(eye, clamped, q, false, ev);
  return ev.potential;
}

double compute_activation_rate(const EyeModel& eye, Muscle m, double u, double a) {
  const MuscleParameters& p = eye.muscles[m];
  const double a_max = max_dynamic_activation(p);
  u = std::clamp(u, 0.0, a_max);
  a = std::clamp(a, 0.0, a_max);
  const double f = 0.5 + 1.5 * a / p.burst_reserve;
  const double tau = u > a ? eye.activation_time_constant * f : eye.deactivation_time_constant / f;
  return (u - a) / tau;
}

double compute_activation_rate_derivative(const EyeModel& eye, Muscle m, double u, double a) {
  const MuscleParameters& p = eye.muscles[m];
  const double a_max = max_dynamic_activation(p);
  if (a < 0.0 || a > a_max) return 0.0;
  u = std::clamp(u, 0.0, a_max);
  const double k = 1.5 / p.burst_reserve;  // df/da
  const double f = 0.5 + k * a;
  if (u > a) {
    const double tau = eye.activation_time_constant * f;
    return -1.0 / tau - (u - a) * k * eye.activation_time_constant / (tau * tau);
  }
  return (k * (u - a) - f) / eye.deactivation_time_constant;
}

}  // namespace eyesim
