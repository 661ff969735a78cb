// The only engine source that includes Simbody.h (STYLE.md §1). Compiled as C++17 and without
// NDEBUG whatever the build type: Debian's Simbody 3.7 was built without NDEBUG and its State
// layout depends on it (debian-deps.md §0). No `using namespace SimTK` (GCC 12 + its operators).
#include "simbody_plant.hpp"

#include <Simbody.h>

#include <vector>

namespace eyesim::detail {
namespace {

// Gimbal frames: F's x, y, z are the head's z (vertical), x (horizontal), y (line of sight), so the
// Gimbal's body-fixed X-Y-Z sequence is Fick's (horizontal, then carried vertical, then torsion)
// and its singularity (middle angle ±90°) is at ±90° elevation, far outside the oculomotor range.
SimTK::Rotation gimbal_frame() {
  SimTK::Mat33 P(0, 1, 0,   //
                 0, 0, 1,   //
                 1, 0, 0);
  return SimTK::Rotation(P, true);
}

class PlantForce : public SimTK::Force::Custom::Implementation {
 public:
  PlantForce(const SimTK::GeneralForceSubsystem& forces, const PlantSetup& setup,
             const std::vector<SimTK::MobilizedBody::Gimbal>& bodies)
      : forces_(forces), setup_(setup), bodies_(bodies) {}

  void realizeTopology(SimTK::State& s) const override {
    SimTK::Vector z(6 * setup_.num_eyes, 0.0);
    for (int e = 0; e < setup_.num_eyes; ++e)
      for (int k = 0; k < 6; ++k) z[6 * e + k] = setup_.a_start[e][k];
    z_ = forces_.allocateZ(s, z);
  }

  void activations(const SimTK::State& s, int e, double* a) const {
    const SimTK::Vector& z = forces_.getZ(s);
    for (int k = 0; k < 6; ++k) a[k] = z[z_ + 6 * e + k];
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    for (int e = 0; e < setup_.num_eyes; ++e) {
      const SimTK::Rotation& R = bodies_[e].getBodyRotation(s);
      const SimTK::Vec3& w = bodies_[e].getBodyAngularVelocity(s);
      double Rm[9], wv[3] = {w[0], w[1], w[2]}, a[6], t[3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rm[3 * i + j] = R.asMat33()(i, j);
      activations(s, e, a);
      setup_.torque(e, Rm, wv, a, t);
      bodies_[e].applyBodyTorque(s, SimTK::Vec3(t[0], t[1], t[2]), bodyForces);
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  void realizeAcceleration(const SimTK::State& s) const override {
    SimTK::Vector& zdot = forces_.updZDot(s);
    for (int e = 0; e < setup_.num_eyes; ++e) {
      double a[6], adot[6];
      activations(s, e, a);
      setup_.activation_rate(s.getTime(), e, a, adot);
      for (int k = 0; k < 6; ++k) zdot[z_ + 6 * e + k] = adot[k];
    }
  }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const PlantSetup& setup_;
  const std::vector<SimTK::MobilizedBody::Gimbal>& bodies_;
  mutable SimTK::ZIndex z_;
};

}  // namespace

struct SimbodyPlant::Impl {
  PlantSetup setup;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody::Gimbal> bodies;
  PlantForce* force = nullptr;  // owned by the force subsystem
  std::unique_ptr<SimTK::Integrator> integrator;
  bool ok = true;
};

SimbodyPlant::SimbodyPlant(PlantSetup setup) : impl_(new Impl) {
  Impl& im = *impl_;
  im.setup = std::move(setup);
  const SimTK::Rotation P = gimbal_frame();
  for (int e = 0; e < im.setup.num_eyes; ++e) {
    const SimTK::Body::Rigid body(SimTK::MassProperties(im.setup.mass[e], SimTK::Vec3(0),
                                                        SimTK::UnitInertia::sphere(im.setup.radius[e])));
    const auto& c = im.setup.centre[e];
    im.bodies.emplace_back(im.matter.Ground(), SimTK::Transform(P, SimTK::Vec3(c[0], c[1], c[2])), body,
                           SimTK::Transform(P, SimTK::Vec3(0)));
  }
  im.force = new PlantForce(im.forces, im.setup, im.bodies);
  SimTK::Force::Custom(im.forces, im.force);
  im.system.realizeTopology();
  SimTK::State s = im.system.getDefaultState();
  for (int e = 0; e < im.setup.num_eyes; ++e) {
    const auto& r = im.setup.R_start[e];
    const SimTK::Rotation R_GB(SimTK::Mat33(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]), true);
    im.bodies[e].setQToFitRotation(s, ~P * R_GB * P);
    im.bodies[e].setU(s, SimTK::Vec3(0));
  }
  switch (im.setup.integrator) {
    case 1: im.integrator.reset(new SimTK::SemiExplicitEuler2Integrator(im.system)); break;
    case 2: im.integrator.reset(new SimTK::CPodesIntegrator(im.system, SimTK::CPodes::BDF)); break;
    default: im.integrator.reset(new SimTK::RungeKuttaMersonIntegrator(im.system)); break;
  }
  im.integrator->setAccuracy(im.setup.accuracy);
  im.integrator->setMaximumStepSize(im.setup.max_step);
  im.integrator->initialize(s);
}

SimbodyPlant::~SimbodyPlant() = default;

bool SimbodyPlant::advance_to(double t) {
  Impl& im = *impl_;
  if (!im.ok) return false;
  try {
    while (im.integrator->getTime() < t - 1e-14) {
      im.integrator->stepTo(t);
      if (im.integrator->isSimulationOver()) {
        im.ok = false;
        break;
      }
    }
  } catch (const std::exception&) {
    im.ok = false;
  }
  return im.ok;
}

void SimbodyPlant::input_changed() { impl_->integrator->reinitialize(SimTK::Stage::Time, false); }
double SimbodyPlant::time() const { return impl_->integrator->getTime(); }
int SimbodyPlant::steps_taken() const { return impl_->integrator->getNumStepsTaken(); }

void SimbodyPlant::read(int e, double* R, double* w, double* a) const {
  const Impl& im = *impl_;
  const SimTK::State& s = im.integrator->getState();
  im.system.realize(s, SimTK::Stage::Velocity);
  const SimTK::Rotation& Rg = im.bodies[e].getBodyRotation(s);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[3 * i + j] = Rg.asMat33()(i, j);
  const SimTK::Vec3& wg = im.bodies[e].getBodyAngularVelocity(s);
  for (int i = 0; i < 3; ++i) w[i] = wg[i];
  im.force->activations(s, e, a);
}

}  // namespace eyesim::detail
