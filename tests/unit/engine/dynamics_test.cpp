// Forward dynamics on Simbody (engine/src/dynamics.cpp, simbody_plant.cpp): the checks a
// physiologist makes before trusting a simulation — no start-up transient, a long damped run
// settles where statics says, both eyes mirror, the frictionless plant conserves energy, passive
// return is overdamped, integrators agree.
#include "eyesim/engine/dynamics.hpp"

#include <gtest/gtest.h>

#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/statics.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;

MuscleActivations command(Side side, double az_deg, double el_deg) {
  InnervationOptions law;
  law.objective = InnervationObjective::Tonic;
  return innervate_gaze(test::default_model().eye(side), GazeDirection{deg(az_deg), deg(el_deg)}, TorsionRule::Listing, law)
      .activations;
}

ExcitationFunction constant(const MuscleActivations& r, const MuscleActivations& l) {
  return [r, l](double, MuscleActivations& ur, MuscleActivations& ul) { ur = r, ul = l; };
}

// Started at the equilibrium of its excitations, the plant stays there: no start-up transient.
TEST(Dynamics, SettledStartHasNoTransient) {
  const MuscleActivations r = command(Side::Right, 12, 6), l = command(Side::Left, 12, 6);
  const auto traj = simulate(test::default_model().right, test::default_model().left, constant(r, l), 0.1, 200);
  const FickAngles q0 = traj.front().right.pose;
  for (const auto& s : traj) {
    EXPECT_NEAR(s.right.pose.h, q0.h, 1e-6);
    EXPECT_NEAR(s.right.pose.v, q0.v, 1e-6);
    EXPECT_LT(s.right.w_OE_O.norm(), 1e-4);
  }
  // The Gimbal's Fick frames reproduce the static pose exactly.
  const EquilibriumResult e = solve_equilibrium(test::default_model().right, r);
  EXPECT_NEAR(traj.front().right.pose.h, e.pose.h, 1e-9);
  EXPECT_NEAR(traj.front().right.pose.t, e.pose.t, 1e-9);
}

// Two routes to one number: a long damped run under a new command settles at the pose statics
// computes for it; and the yoked left eye ends at the mirrored pose.
TEST(Dynamics, LongRunSettlesAtTheStaticEquilibrium) {
  const MuscleActivations r0 = command(Side::Right, 0, 0), l0 = command(Side::Left, 0, 0);
  const MuscleActivations r1 = command(Side::Right, -15, 10), l1 = command(Side::Left, -15, 10);
  const ExcitationFunction u = [&](double t, MuscleActivations& ur, MuscleActivations& ul) {
    ur = t < 0.01 ? r0 : r1;
    ul = t < 0.01 ? l0 : l1;
  };
  // Step-only commands settle slowly (passive time constant ~0.4 s): run 12 time constants.
  const auto traj = simulate(test::default_model().right, test::default_model().left, u, 5.0, 10);
  const EquilibriumResult er = solve_equilibrium(test::default_model().right, r1);
  const EquilibriumResult el = solve_equilibrium(test::default_model().left, l1);
  const auto& end = traj.back();
  EXPECT_NEAR(end.right.pose.h, er.pose.h, deg(0.01));
  EXPECT_NEAR(end.right.pose.v, er.pose.v, deg(0.01));
  EXPECT_NEAR(end.right.pose.t, er.pose.t, deg(0.01));
  EXPECT_NEAR(end.left.pose.h, el.pose.h, deg(0.01));
  EXPECT_NEAR(gaze_from_fick(Side::Right, end.right.pose).az, deg(-15), deg(0.05));
  EXPECT_NEAR(gaze_from_fick(Side::Left, end.left.pose).az, deg(-15), deg(0.05));
  EXPECT_NEAR(gaze_from_fick(Side::Right, end.right.pose).el, deg(10), deg(0.05));
}

// With activations frozen and every velocity-dependent force removed, the plant is conservative:
// kinetic + potential energy stays constant to the integrator's accuracy.
TEST(Dynamics, FrictionlessPlantConservesEnergy) {
  const EyeModel& eye = test::default_model().right;
  const MuscleActivations a = command(Side::Right, 0, 0);
  SimulationOptions o;
  o.damped = false;
  o.frozen_activations = true;
  o.accuracy = 1e-7;
  o.simulate_left = false;
  o.initial_pose_right = FickAngles{deg(10), deg(-5), 0};  // released at rest, off equilibrium
  Simulation sim(eye, test::default_model().left, constant(a, a), o);
  const double inertia = 0.4 * eye.globe_mass * eye.globe_radius * eye.globe_radius;
  auto energy = [&] {
    const EyeSample s = sim.sample().right;
    return 0.5 * inertia * s.w_OE_O.squaredNorm() + compute_plant_potential(eye, s.pose, a);
  };
  const double e0 = energy();
  double worst = 0, swing = 0;
  for (int i = 1; i <= 100; ++i) {
    ASSERT_TRUE(sim.advance_to(i * 1e-3));
    worst = std::max(worst, std::abs(energy() - e0));
    swing = std::max(swing, std::abs(sim.sample().right.pose.h - deg(10)));
  }
  EXPECT_GT(swing, deg(5));                  // it really moved
  EXPECT_LT(worst, 1e-5 * std::abs(e0) + 1e-9);  // relative drift below 1e-5 at accuracy 1e-7
}

// Passive return: a held eccentric eye released to the primary-position command goes back without
// overshoot (overdamped); its 63 % time is printed for docs/model.md.
TEST(Dynamics, PassiveReturnIsOverdamped) {
  const MuscleActivations r0 = command(Side::Right, 20, 0), r1 = command(Side::Right, 0, 0);
  SimulationOptions o;
  o.simulate_left = false;
  const ExcitationFunction u = [&](double t, MuscleActivations& ur, MuscleActivations& ul) {
    ur = t < 0.005 ? r0 : r1;
    ul = ur;
  };
  const auto traj = simulate(test::default_model().right, test::default_model().left, u, 1.5, 1000, o);
  const double h0 = traj.front().right.pose.h, h_end = traj.back().right.pose.h;
  ASSERT_LT(h0, deg(-15));
  double t63 = -1;
  for (const auto& s : traj) {
    EXPECT_LE(s.right.pose.h, h_end + deg(0.05)) << "overshoot at t = " << s.time;
    if (t63 < 0 && (s.right.pose.h - h0) > 0.632 * (h_end - h0)) t63 = s.time - 0.005;
  }
  EXPECT_GT(t63, 0);
  std::printf("passive return from 20 deg: 63 %% after %.0f ms\n", t63 * 1e3);
}

// The integrators agree on a pulse–step saccade.
TEST(Dynamics, IntegratorsAgree) {
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = 0.03;
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  std::vector<FickAngles> ends;
  for (IntegratorKind k : {IntegratorKind::RungeKuttaMerson, IntegratorKind::CPodes}) {
    SimulationOptions o;
    o.integrator = k;
    o.accuracy = 1e-6;
    ends.push_back(simulate(test::default_model().right, test::default_model().left, u, 0.2, 100, o).back().right.pose);
  }
  EXPECT_NEAR(ends[0].h, ends[1].h, deg(0.01));
  EXPECT_NEAR(ends[0].v, ends[1].v, deg(0.01));
}

// A pulse–step saccade whose width is solved lands on its target and stays there, both eyes.
TEST(Dynamics, PulseStepSaccadeLandsOnTarget) {
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = solve_pulse_width(test::default_model().right, p);
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  const auto traj = simulate(test::default_model().right, test::default_model().left, u, 0.5, 1000);
  double peak = 0;
  for (const auto& s : traj) peak = std::max(peak, s.right.w_OE_O.norm());
  EXPECT_LT(units::rad_to_deg(peak), 1000);  // never faster than the model's unloaded limit
  for (const auto* eye : {&traj.back().right, &traj.back().left}) {
    const Side side = eye == &traj.back().right ? Side::Right : Side::Left;
    EXPECT_NEAR(units::rad_to_deg(gaze_from_fick(side, eye->pose).az), 10, 0.5);
  }
  // No drift over the last 300 ms.
  EXPECT_NEAR(traj[200].right.pose.h, traj.back().right.pose.h, deg(0.1));
}

}  // namespace
}  // namespace eyesim
