#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eyesim/engine/dynamics.hpp"

#include <Eigen/LU>
#include "eyesim/engine/metabolics.hpp"
#include "eyesim/engine/statics.hpp"
#include "rosenbrock_plant.hpp"
#include "simbody_plant.hpp"

namespace eyesim {

std::string_view integrator_name(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::RungeKuttaMerson: return "rkm";
    case IntegratorKind::SemiExplicitEuler2: return "see2";
    case IntegratorKind::CPodes: return "cpodes";
    case IntegratorKind::Rosenbrock: return "ros2";
  }
  return "unknown";
}

double default_accuracy(IntegratorKind k) { return k == IntegratorKind::Rosenbrock ? 3e-3 : 1e-4; }
double default_max_step(IntegratorKind k) { return k == IntegratorKind::Rosenbrock ? 5e-3 : 2e-3; }

namespace {
Mat3 row_major(const double* R) {
  Mat3 m;
  m << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  return m;
}
}  // namespace

struct Simulation::Impl {
  EyeModel right, left;
  std::vector<const EyeModel*> eyes;  // the simulated ones, in plant order
  ExcitationFunction excitation;
  std::unique_ptr<detail::SimbodyPlant> plant;        // one of the two
  std::unique_ptr<detail::RosenbrockPlant> native;

  void excitations(double t, MuscleActivations& r, MuscleActivations& l) const {
    for (Muscle m : kAllMuscles) r[m] = l[m] = 0;
    if (excitation) excitation(t, r, l);
    // Each muscle up to its burst ceiling (max_dynamic_activation): a palsied muscle's cap and the
    // tetanic reserve above the seed's fixation F_max.
    for (Muscle m : kAllMuscles) {
      r[m] = std::clamp(r[m], 0.0, max_dynamic_activation(right.muscles[m]));
      l[m] = std::clamp(l[m], 0.0, max_dynamic_activation(left.muscles[m]));
    }
  }
};

namespace {
// The rest pose with elastic tendons: the rigid-tendon equilibrium, then Newton on the torque with
// every fibre at rest (compute_static_fiber_length), Jacobian by central differences.
FickAngles settle_with_elastic_tendons(const EyeModel& eye, const MuscleActivations& a) {
  FickAngles q = solve_equilibrium(eye, a).pose;
  auto torque = [&](const FickAngles& p) { return compute_plant_torque(eye, p, Vec3::Zero(), a, nullptr, true).torque_O; };
  for (int it = 0; it < 20; ++it) {
    const Vec3 t = torque(q);
    if (t.norm() < 1e-13) break;
    Mat3 J;
    for (int k = 0; k < 3; ++k) {
      FickAngles p = q, m = q;
      const double d = 1e-7;
      (k == 0 ? p.h : k == 1 ? p.v : p.t) += d;
      (k == 0 ? m.h : k == 1 ? m.v : m.t) -= d;
      J.col(k) = (torque(p) - torque(m)) / (2 * d);
    }
    const Vec3 dq = J.fullPivLu().solve(-t);
    q.h += dq[0];
    q.v += dq[1];
    q.t += dq[2];
  }
  return q;
}
}  // namespace

void check_simulation_options(const EyeModel& right, const EyeModel& left, const SimulationOptions& options) {
  if (options.accuracy) require_in_range(*options.accuracy, kMinAccuracy, kMaxAccuracy, "accuracy");
  if (options.max_step) require_in_range(*options.max_step, 1e-9, 1, "max_step");
  if (options.integrator == IntegratorKind::Rosenbrock) return;
  for (const EyeModel* eye : {&right, &left})
    if ((eye == &right ? options.simulate_right : options.simulate_left) && has_elastic_tendon(*eye))
      throw InputError("integrator", "the model has elastic tendons, which only ros2 simulates (the Simbody plant has no "
                                     "fibre states)");
  if (options.prescribed_activations)
    throw InputError("prescribed_activations", "prescribed activations need the ros2 integrator (Simbody's plant "
                                               "integrates them)");
}

Simulation::Simulation(const EyeModel& right, const EyeModel& left, ExcitationFunction excitation,
                       const SimulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  check_simulation_options(right, left, options);
  Impl& im = *impl_;
  im.right = right;
  im.left = left;
  im.excitation = std::move(excitation);
  if (options.simulate_right) im.eyes.push_back(&im.right);
  if (options.simulate_left) im.eyes.push_back(&im.left);
  MuscleActivations ur, ul;
  im.excitations(0.0, ur, ul);
  std::vector<FickAngles> q_start;
  for (const EyeModel* eye : im.eyes) {
    // Start settled: activations = excitations, at their static equilibrium, at rest.
    const std::optional<FickAngles>& given =
        eye->side == Side::Right ? options.initial_pose_right : options.initial_pose_left;
    const MuscleActivations& u0 = eye->side == Side::Right ? ur : ul;
    if (given) q_start.push_back(*given);
    else if (has_elastic_tendon(*eye)) q_start.push_back(settle_with_elastic_tendons(*eye, u0));
    else q_start.push_back(solve_equilibrium(*eye, u0).pose);
  }
  Impl* self = &im;
  const bool damped = options.damped, frozen = options.frozen_activations;
  std::vector<MuscleActivations> a_start;
  for (const EyeModel* eye : im.eyes) {
    const bool right_eye = eye->side == Side::Right;
    const std::optional<MuscleActivations>& given = right_eye ? options.initial_activation_right : options.initial_activation_left;
    a_start.push_back(given && !options.prescribed_activations ? *given : (right_eye ? ur : ul));
  }
  if (options.integrator == IntegratorKind::Rosenbrock) {
    detail::RosenbrockSetup rs;
    rs.eyes = im.eyes;
    rs.q_start = q_start;
    rs.a_start = a_start;
    rs.prescribed_activations = options.prescribed_activations;
    rs.excitation = [self](double t, int e, MuscleActivations& u) {
      MuscleActivations r, l;
      self->excitations(t, r, l);
      u = self->eyes[e]->side == Side::Right ? r : l;
    };
    rs.damped = damped;
    rs.frozen_activations = frozen;
    rs.accuracy = options.accuracy.value_or(default_accuracy(options.integrator));
    rs.max_step = options.max_step.value_or(default_max_step(options.integrator));
    im.native = std::make_unique<detail::RosenbrockPlant>(std::move(rs));
    return;
  }
  detail::PlantSetup setup;
  setup.num_eyes = static_cast<int>(im.eyes.size());
  for (int e = 0; e < setup.num_eyes; ++e) {
    const EyeModel& eye = *im.eyes[e];
    setup.centre[e] = {eye.side == Side::Right ? 0.031 : -0.031, 0, 0};
    setup.mass[e] = eye.globe_mass;
    setup.radius[e] = eye.globe_radius;
    const Mat3 R = compute_R_OE(eye.side, q_start[e]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) setup.R_start[e][3 * i + j] = R(i, j);
    for (int k = 0; k < kNumMuscles; ++k) setup.a_start[e][k] = a_start[e].values[k];
  }
  setup.torque = [self, damped](int e, const double* R, const double* w, const double* a, double* out) {
    const EyeModel& eye = *self->eyes[e];
    MuscleActivations act;
    for (int k = 0; k < kNumMuscles; ++k) act.values[k] = a[k];
    const PlantTorque t =
        compute_plant_torque(eye, compute_fick_angles(eye.side, row_major(R)), Vec3(w[0], w[1], w[2]), act, damped);
    for (int i = 0; i < 3; ++i) out[i] = t.torque_O[i];
  };
  setup.activation_rate = [self, frozen](double t, int e, const double* a, double* adot) {
    if (frozen) {
      for (int k = 0; k < kNumMuscles; ++k) adot[k] = 0;
      return;
    }
    MuscleActivations ur2, ul2;
    self->excitations(t, ur2, ul2);
    const EyeModel& eye = *self->eyes[e];
    const MuscleActivations& u = eye.side == Side::Right ? ur2 : ul2;
    for (int k = 0; k < kNumMuscles; ++k) adot[k] = compute_activation_rate(eye, static_cast<Muscle>(k), u.values[k], a[k]);
  };
  setup.integrator = static_cast<int>(options.integrator);
  setup.accuracy = options.accuracy.value_or(default_accuracy(options.integrator));
  setup.max_step = options.max_step.value_or(default_max_step(options.integrator));
  im.plant = std::make_unique<detail::SimbodyPlant>(std::move(setup));
}

Simulation::~Simulation() = default;

void Simulation::set_excitation(ExcitationFunction excitation) {
  impl_->excitation = std::move(excitation);
  if (impl_->native) impl_->native->input_changed();
  else impl_->plant->input_changed();
}

bool Simulation::advance_to(double t) {
  return impl_->native ? impl_->native->advance_to(t) : impl_->plant->advance_to(t);
}
double Simulation::time() const { return impl_->native ? impl_->native->time() : impl_->plant->time(); }
int Simulation::steps_taken() const {
  return impl_->native ? impl_->native->steps_taken() : impl_->plant->steps_taken();
}

TrajectorySample Simulation::sample() const {
  const Impl& im = *impl_;
  TrajectorySample out;
  out.time = time();
  MuscleActivations ur, ul;
  im.excitations(out.time, ur, ul);
  for (int e = 0; e < static_cast<int>(im.eyes.size()); ++e) {
    const EyeModel& eye = *im.eyes[e];
    EyeSample& es = eye.side == Side::Right ? out.right : out.left;
    std::optional<PlantTorque> native_torque;
    if (im.native) {
      im.native->read(e, es.pose, es.w_OE_O, es.activation);
      native_torque = im.native->torque(e);
    } else {
      double R[9], w[3], a[6];
      im.plant->read(e, R, w, a);
      es.pose = compute_fick_angles(eye.side, row_major(R));
      es.w_OE_O = Vec3(w[0], w[1], w[2]);
      for (int k = 0; k < kNumMuscles; ++k) es.activation.values[k] = a[k];
    }
    es.excitation = eye.side == Side::Right ? ur : ul;
    const PlantTorque t =
        native_torque ? *native_torque : compute_plant_torque(eye, es.pose, es.w_OE_O, es.activation);
    es.tension = t.tension;
    for (Muscle m : kAllMuscles)
      es.metabolic_rate += compute_metabolic_rate(eye.muscles[m], eye.metabolics, es.excitation[m],
                                                  std::clamp(es.activation[m], 0.0, max_dynamic_activation(eye.muscles[m])), t.norm_fiber_length[m],
                                                  t.fiber_velocity[m], t.active_force[m], t.active_force_length[m])
                               .total;
  }
  return out;
}

std::vector<TrajectorySample> simulate(const EyeModel& right, const EyeModel& left, const ExcitationFunction& u,
                                       double duration, double rate, const SimulationOptions& options,
                                       double* failed_at) {
  Simulation sim(right, left, u, options);
  std::vector<TrajectorySample> out;
  const int n = static_cast<int>(std::floor(duration * rate + 1e-9));
  out.reserve(static_cast<std::size_t>(n) + 1);
  out.push_back(sim.sample());
  if (failed_at) *failed_at = -1;
  for (int i = 1; i <= n; ++i) {
    if (!sim.advance_to(i / rate)) {
      if (failed_at) *failed_at = sim.time();
      return out;
    }
    out.push_back(sim.sample());
  }
  return out;
}

}  // namespace eyesim
