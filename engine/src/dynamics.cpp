#include <algorithm>
#include <cmath>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/metabolics.hpp"
#include "eyesim/engine/statics.hpp"
#include "simbody_plant.hpp"

namespace eyesim {

std::string_view integrator_name(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::RungeKuttaMerson: return "rkm";
    case IntegratorKind::SemiExplicitEuler2: return "see2";
    case IntegratorKind::CPodes: return "cpodes";
  }
  return "unknown";
}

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
  std::unique_ptr<detail::SimbodyPlant> plant;

  void excitations(double t, MuscleActivations& r, MuscleActivations& l) const {
    for (Muscle m : kAllMuscles) r[m] = l[m] = 0;
    if (excitation) excitation(t, r, l);
    for (Muscle m : kAllMuscles) {
      r[m] = std::clamp(r[m], 0.0, 1.0);
      l[m] = std::clamp(l[m], 0.0, 1.0);
    }
  }
};

Simulation::Simulation(const EyeModel& right, const EyeModel& left, ExcitationFunction excitation,
                       const SimulationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.right = right;
  im.left = left;
  im.excitation = std::move(excitation);
  if (options.simulate_right) im.eyes.push_back(&im.right);
  if (options.simulate_left) im.eyes.push_back(&im.left);
  MuscleActivations ur, ul;
  im.excitations(0.0, ur, ul);
  detail::PlantSetup setup;
  setup.num_eyes = static_cast<int>(im.eyes.size());
  for (int e = 0; e < setup.num_eyes; ++e) {
    const EyeModel& eye = *im.eyes[e];
    const MuscleActivations& u = eye.side == Side::Right ? ur : ul;
    setup.centre[e] = {eye.side == Side::Right ? 0.031 : -0.031, 0, 0};
    setup.mass[e] = eye.globe_mass;
    setup.radius[e] = eye.globe_radius;
    // Start settled: activations = excitations, at their static equilibrium, at rest.
    const std::optional<FickAngles>& given = eye.side == Side::Right ? options.initial_pose_right : options.initial_pose_left;
    const Mat3 R = compute_R_OE(eye.side, given ? *given : solve_equilibrium(eye, u).pose);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) setup.R_start[e][3 * i + j] = R(i, j);
    for (int k = 0; k < kNumMuscles; ++k) setup.a_start[e][k] = u.values[k];
  }
  Impl* self = &im;
  const bool damped = options.damped, frozen = options.frozen_activations;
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
    for (int k = 0; k < kNumMuscles; ++k) adot[k] = compute_activation_rate(eye, u.values[k], a[k]);
  };
  setup.integrator = static_cast<int>(options.integrator);
  setup.accuracy = options.accuracy;
  setup.max_step = options.max_step;
  im.plant = std::make_unique<detail::SimbodyPlant>(std::move(setup));
}

Simulation::~Simulation() = default;

void Simulation::set_excitation(ExcitationFunction excitation) {
  impl_->excitation = std::move(excitation);
  impl_->plant->input_changed();
}

bool Simulation::advance_to(double t) { return impl_->plant->advance_to(t); }
double Simulation::time() const { return impl_->plant->time(); }
int Simulation::steps_taken() const { return impl_->plant->steps_taken(); }

TrajectorySample Simulation::sample() const {
  const Impl& im = *impl_;
  TrajectorySample out;
  out.time = time();
  MuscleActivations ur, ul;
  im.excitations(out.time, ur, ul);
  for (int e = 0; e < static_cast<int>(im.eyes.size()); ++e) {
    const EyeModel& eye = *im.eyes[e];
    double R[9], w[3], a[6];
    im.plant->read(e, R, w, a);
    EyeSample& es = eye.side == Side::Right ? out.right : out.left;
    es.pose = compute_fick_angles(eye.side, row_major(R));
    es.w_OE_O = Vec3(w[0], w[1], w[2]);
    for (int k = 0; k < kNumMuscles; ++k) es.activation.values[k] = a[k];
    es.excitation = eye.side == Side::Right ? ur : ul;
    const PlantTorque t = compute_plant_torque(eye, es.pose, es.w_OE_O, es.activation);
    es.tension = t.tension;
    for (Muscle m : kAllMuscles)
      es.metabolic_rate += compute_metabolic_rate(eye.muscles[m], eye.metabolics, es.excitation[m],
                                                  std::clamp(es.activation[m], 0.0, 1.0), t.norm_fiber_length[m],
                                                  t.lengthening_speed[m], t.active_force[m])
                               .total;
  }
  return out;
}

std::vector<TrajectorySample> simulate(const EyeModel& right, const EyeModel& left, const ExcitationFunction& u,
                                       double duration, double rate, const SimulationOptions& options,
                                       double* failed_at) {
  Simulation sim(right, left, u, options);
  std::vector<TrajectorySample> out;
  out.push_back(sim.sample());
  const int n = static_cast<int>(std::floor(duration * rate + 1e-9));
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
