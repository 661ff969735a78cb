// Forward dynamics (engine/src/dynamics/dynamics.cpp; Simbody in simbody_plant.cpp, the engine's ROS2 in
// rosenbrock_plant.cpp): the checks a physiologist makes before trusting a simulation — no start-up
// transient, a long damped run settles where statics says, both eyes mirror, the frictionless plant
// conserves energy, passive return is overdamped, integrators agree — and the checks of the native
// integrator against Simbody as the solver of record.
#include "eyesim/engine/dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/statics.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;

MuscleActivations command(Side side, double az_deg, double el_deg) {
  return innervate_gaze(test::default_model().eye(side), GazeDirection{deg(az_deg), deg(el_deg)}, TorsionRule::Listing,
                        clinic_innervation_law())
      .activations;
}

ExcitationFunction constant(const MuscleActivations& r, const MuscleActivations& l) {
  return [r, l](double, MuscleActivations& ur, MuscleActivations& ul) { ur = r, ul = l; };
}

// The analytic pieces of ROS2's Jacobian against central differences: ∂ȧ/∂a of the activation
// dynamics (both branches), and ∂τ/∂a_m = (∂T_m/∂a)·m_m of the plant torque.
TEST(Dynamics, ActivationJacobianMatchesFiniteDifferences) {
  const EyeModel& eye = test::default_model().right;
  // Up to the burst ceiling (burst_reserve = 2.145 in the default model: activations above 1).
  for (double u : {0.0, 0.05, 0.4, 1.0, 2.0})
    for (double a : {0.03, 0.3, 0.7, 0.97, 1.5, 2.1}) {
      const double d = 1e-6;
      const double fd =
          (compute_activation_rate(eye, Muscle::LR, u, a + d) - compute_activation_rate(eye, Muscle::LR, u, a - d)) / (2 * d);
      EXPECT_NEAR(compute_activation_rate_derivative(eye, Muscle::LR, u, a), fd, 1e-6 * std::abs(fd) + 1e-3) << u << " " << a;
    }
  MuscleActivations a = command(Side::Right, 10, 5);
  const FickAngles q{-0.15, 0.08, 0.01};
  const Vec3 w(0.5, -1.0, 0.2);
  const PlantTorque t = compute_plant_torque(eye, q, w, a);
  for (Muscle m : kAllMuscles) {
    MuscleActivations ap = a, am = a;
    ap[m] += 1e-6;
    am[m] -= 1e-6;
    const Vec3 fd = (compute_plant_torque(eye, q, w, ap).torque_O - compute_plant_torque(eye, q, w, am).torque_O) / 2e-6;
    const Vec3 analytic = t.dtension_dactivation[m] * t.moment_arm_O[m];
    EXPECT_LT((analytic - fd).norm(), 1e-6 * fd.norm() + 1e-12) << muscle_name(m);
    EXPECT_GT(fd.norm(), 0);
  }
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
// kinetic + potential energy stays constant to the integrator's accuracy — for ROS2 (L-stable, so
// numerically dissipative at large steps) and for Simbody's CPodes.
class FrictionlessPlant : public ::testing::TestWithParam<IntegratorKind> {};
INSTANTIATE_TEST_SUITE_P(Dynamics, FrictionlessPlant, ::testing::Values(IntegratorKind::Rosenbrock, IntegratorKind::CPodes),
                         [](const auto& info) { return std::string(integrator_name(info.param)); });
TEST_P(FrictionlessPlant, ConservesEnergy) {
  const EyeModel& eye = test::default_model().right;
  const MuscleActivations a = command(Side::Right, 0, 0);
  SimulationOptions o;
  o.integrator = GetParam();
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
  for (IntegratorKind k : {IntegratorKind::RungeKuttaMerson, IntegratorKind::CPodes, IntegratorKind::Rosenbrock}) {
    SimulationOptions o;
    o.integrator = k;
    o.accuracy = 1e-6;
    ends.push_back(simulate(test::default_model().right, test::default_model().left, u, 0.2, 100, o).back().right.pose);
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(ends[0].h, ends[k].h, deg(0.01));
    EXPECT_NEAR(ends[0].v, ends[k].v, deg(0.01));
  }
}

// The accuracy claimed for the default integrator (ROS2 at its default 3e-3, docs/model.md): a 10°
// pulse–step of both eyes, 250 ms at 1 kHz, against Simbody's Runge–Kutta–Merson at 1e-9 with
// 0.1 ms steps: every pose angle within 0.02°, the angular speed within 1.5 % of the peak.
TEST(Dynamics, DefaultIntegratorMatchesTightSimbodyReference) {
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  solve_pulses(test::default_model().right, test::default_model().left, p);  // the real 10° burst
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  SimulationOptions ref;
  ref.integrator = IntegratorKind::RungeKuttaMerson;
  ref.accuracy = 1e-9;
  ref.max_step = 1e-4;
  const auto R = simulate(test::default_model().right, test::default_model().left, u, 0.25, 1000, ref);
  const auto X = simulate(test::default_model().right, test::default_model().left, u, 0.25, 1000);
  ASSERT_EQ(R.size(), X.size());
  double peak = 0, pose_err = 0, speed_err = 0;
  for (std::size_t i = 0; i < R.size(); ++i) {
    for (const auto& [x, r] : {std::pair{&X[i].right, &R[i].right}, std::pair{&X[i].left, &R[i].left}}) {
      peak = std::max(peak, r->w_OE_O.norm());
      pose_err = std::max({pose_err, std::abs(x->pose.h - r->pose.h), std::abs(x->pose.v - r->pose.v),
                           std::abs(x->pose.t - r->pose.t)});
      speed_err = std::max(speed_err, (x->w_OE_O - r->w_OE_O).norm());
    }
  }
  ASSERT_GT(peak, deg(150));  // it is a saccade
  EXPECT_LT(pose_err, deg(0.02));
  EXPECT_LT(speed_err, 0.015 * peak);
  std::printf("ROS2 vs reference: %.4f deg, %.2f deg/s (%.2f %% of the %.0f deg/s peak)\n", pose_err * 180 / M_PI,
              speed_err * 180 / M_PI, 100 * speed_err / peak, peak * 180 / M_PI);
}

// At the tightest accuracy the CLI accepts (1e-9) ROS2 still runs through the pulse's jumps (the
// step across a located jump is accepted; refusing it once stopped the run at the pulse onset) and
// agrees with the tight Simbody reference far below the default's error.
TEST(Dynamics, TightestAccuracyRunsThroughExcitationJumps) {
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = 0.0766;
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  SimulationOptions o;
  o.accuracy = 1e-9;
  o.simulate_left = false;
  double failed_at = 0;
  const auto X = simulate(test::default_model().right, test::default_model().left, u, 0.12, 200, o, &failed_at);
  ASSERT_LT(failed_at, 0) << "failed at " << failed_at;
  SimulationOptions ref;
  ref.integrator = IntegratorKind::RungeKuttaMerson;
  ref.accuracy = 1e-9;
  ref.max_step = 1e-4;
  ref.simulate_left = false;
  const auto R = simulate(test::default_model().right, test::default_model().left, u, 0.12, 200, ref);
  ASSERT_EQ(X.size(), R.size());
  for (std::size_t i = 0; i < X.size(); ++i) EXPECT_NEAR(X[i].right.pose.h, R[i].right.pose.h, deg(1e-4)) << X[i].time;
}

// ROS2 reads samples off its dense output, so the output rate does not change the solution: a run
// sampled at 100 Hz and at 1 kHz agree at the common times (same steps, same interpolant).
TEST(Dynamics, OutputRateDoesNotChangeTheSolution) {
  PulseStep p;
  p.to = GazeDirection{deg(-12), deg(4)};
  p.pulse_width = 0.08;
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  const auto slow = simulate(test::default_model().right, test::default_model().left, u, 0.2, 100);
  const auto fast = simulate(test::default_model().right, test::default_model().left, u, 0.2, 1000);
  ASSERT_EQ(slow.size(), 21u);
  for (std::size_t i = 0; i < slow.size(); ++i) {
    const EyeSample &a = slow[i].left, &b = fast[10 * i].left;
    EXPECT_NEAR(a.pose.h, b.pose.h, 1e-12) << "t = " << slow[i].time;
    EXPECT_NEAR(a.pose.v, b.pose.v, 1e-12);
    EXPECT_NEAR(a.w_OE_O.norm(), b.w_OE_O.norm(), 1e-10);
    EXPECT_NEAR(a.tension[Muscle::MR], b.tension[Muscle::MR], 1e-10);
  }
}

// An excitation jump is located on the input, so no step straddles it: until the jump the eye
// sits exactly where it started (a straddling step would start it early).
TEST(Dynamics, NothingMovesBeforeAnExcitationJump) {
  const MuscleActivations r0 = command(Side::Right, 0, 0), r1 = command(Side::Right, 20, 0);
  const double t_jump = 0.0123456;
  const ExcitationFunction u = [&](double t, MuscleActivations& ur, MuscleActivations& ul) {
    ur = t < t_jump ? r0 : r1;
    ul = ur;
  };
  SimulationOptions o;
  o.simulate_left = false;
  Simulation sim(test::default_model().right, test::default_model().left, u, o);
  const FickAngles q0 = sim.sample().right.pose;
  ASSERT_TRUE(sim.advance_to(t_jump - 1e-6));
  EXPECT_NEAR(sim.sample().right.pose.h, q0.h, 1e-12);
  EXPECT_LT(sim.sample().right.w_OE_O.norm(), 1e-9);
  ASSERT_TRUE(sim.advance_to(t_jump + 0.01));
  EXPECT_GT(std::abs(sim.sample().right.pose.h - q0.h), deg(0.2));  // and then it does move
}

// Prescribed activations isolate the mechanics: feeding a run's own activations (sampled at 1 kHz,
// interpolated linearly) back as prescribed activations reproduces its pose; Simbody's plant,
// which integrates activations as states, refuses them.
TEST(Dynamics, PrescribedActivationsReproduceTheRunTheyCameFrom) {
  PulseStep p;
  p.to = GazeDirection{deg(8), deg(-6)};
  p.pulse_width = 0.06;
  const ExcitationFunction u = make_pulse_step(test::default_model().right, test::default_model().left, p);
  const auto run = simulate(test::default_model().right, test::default_model().left, u, 0.2, 1000);
  const ExcitationFunction activations = [&run](double t, MuscleActivations& r, MuscleActivations& l) {
    const double x = std::clamp(t * 1000.0, 0.0, static_cast<double>(run.size() - 1));
    const std::size_t i = std::min(static_cast<std::size_t>(x), run.size() - 2);
    const double f = x - static_cast<double>(i);
    for (Muscle m : kAllMuscles) {
      r[m] = (1 - f) * run[i].right.activation[m] + f * run[i + 1].right.activation[m];
      l[m] = (1 - f) * run[i].left.activation[m] + f * run[i + 1].left.activation[m];
    }
  };
  SimulationOptions o;
  o.prescribed_activations = true;
  const auto replay = simulate(test::default_model().right, test::default_model().left, activations, 0.2, 1000, o);
  ASSERT_EQ(replay.size(), run.size());
  double worst = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    worst = std::max({worst, std::abs(replay[i].right.pose.h - run[i].right.pose.h),
                      std::abs(replay[i].left.pose.v - run[i].left.pose.v)});
    EXPECT_NEAR(replay[i].right.activation[Muscle::LR], run[i].right.activation[Muscle::LR], 1e-12);
  }
  EXPECT_GT(std::abs(run.back().right.pose.h - run.front().right.pose.h), deg(5));
  EXPECT_LT(worst, deg(0.05));
  o.integrator = IntegratorKind::CPodes;
  EXPECT_THROW(Simulation(test::default_model().right, test::default_model().left, activations, o), InputError);  // check_simulation_options: exit 2, not 1
}

// Elastic tendons (ROS2 only): the eye starts at rest where fibre, tendon and tissue balance (no
// transient), and as the tendon stiffens and the fibre damping vanishes the saccade converges to
// the rigid-tendon one — the limit the rigid model stands for. Simbody's plant and the undamped
// plant refuse elastic tendons.
EyeModel with_elastic_tendons(EyeModel eye, double strain, double fiber_damping) {
  for (Muscle m : kAllMuscles) {
    MuscleParameters& p = eye.muscles[m];
    p.rigid_tendon = false;
    p.tendon_force_length.strain_at_one_norm_force = strain;
    p.fiber_damping = fiber_damping;
    build_muscle_curves(p);
  }
  return eye;
}

TEST(Dynamics, ElasticTendonsStartAtRestAndTendToTheRigidLimit) {
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = 0.04;
  const EyeModel& rigid_r = test::default_model().right;
  const EyeModel& rigid_l = test::default_model().left;
  const ExcitationFunction u = make_pulse_step(rigid_r, rigid_l, p);
  SimulationOptions o;
  o.simulate_left = false;
  const auto rigid = simulate(rigid_r, rigid_l, u, 0.15, 1000, o);
  double previous = 1e9;
  for (double strain : {0.049, 0.01, 0.002}) {
    const EyeModel elastic = with_elastic_tendons(rigid_r, strain, 1e-3);
    double failed_at = 0;
    const auto run = simulate(elastic, rigid_l, u, 0.15, 1000, o, &failed_at);
    ASSERT_LT(failed_at, 0) << strain;
    ASSERT_EQ(run.size(), rigid.size());
    double before_onset = 0, worst = 0;
    for (std::size_t i = 0; i < run.size(); ++i) {
      if (run[i].time < p.onset) before_onset = std::max(before_onset, std::abs(run[i].right.pose.h - run[0].right.pose.h));
      worst = std::max(worst, std::abs(run[i].right.pose.h - rigid[i].right.pose.h));
    }
    EXPECT_LT(before_onset, 1e-9) << "start-up transient, strain " << strain;
    EXPECT_LT(worst, previous) << "not converging at strain " << strain;
    previous = worst;
  }
  EXPECT_LT(previous, deg(0.1));
  SimulationOptions simbody = o;
  simbody.integrator = IntegratorKind::CPodes;
  const EyeModel elastic = with_elastic_tendons(rigid_r, 0.049, 0.1);
  EXPECT_THROW(Simulation(elastic, rigid_l, u, simbody), InputError);
  SimulationOptions undamped = o;
  undamped.damped = false;
  EXPECT_THROW(simulate(elastic, rigid_l, u, 0.02, 100, undamped), std::invalid_argument);
}

// Whatever the input — random piecewise-constant excitations of all twelve muscles (up to the burst
// ceiling), jumping every
// 2–40 ms — the default integrator neither fails nor produces a non-finite number, and no eye turns
// faster than the seed's ~1000 °/s. Seeded; 40 runs, four of them with elastic tendons.
TEST(Dynamics, RandomInputsNeverFailNorRunAway) {
  std::mt19937 rng(20261212);
  // Up to the burst ceiling (2.145 in the default model), which only saccadic bursts reach.
  std::uniform_real_distribution<double> level(0.0, 2.145), gap(0.002, 0.04);
  for (int run = 0; run < 40; ++run) {
    std::vector<double> times{0};
    std::vector<MuscleActivations> right(1), left(1);
    for (Muscle m : kAllMuscles) right[0][m] = left[0][m] = 0.1;
    while (times.back() < 0.3) {
      times.push_back(times.back() + gap(rng));
      MuscleActivations r, l;
      for (Muscle m : kAllMuscles) r[m] = level(rng), l[m] = level(rng);
      right.push_back(r);
      left.push_back(l);
    }
    const ExcitationFunction u = [&](double t, MuscleActivations& r, MuscleActivations& l) {
      const std::size_t i = std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1;
      r = right[i];
      l = left[i];
    };
    const bool elastic = run % 10 == 9;
    const EyeModel eye_r = elastic ? with_elastic_tendons(test::default_model().right, 0.049, 0.1) : test::default_model().right;
    double failed_at = 0;
    const auto traj = simulate(eye_r, test::default_model().left, u, 0.3, 500, {}, &failed_at);
    ASSERT_LT(failed_at, 0) << "run " << run << " failed at " << failed_at;
    for (const auto& x : traj)
      for (const EyeSample* e : {&x.right, &x.left}) {
        ASSERT_TRUE(std::isfinite(e->pose.h) && std::isfinite(e->pose.v) && std::isfinite(e->pose.t) &&
                    std::isfinite(e->metabolic_rate))
            << "run " << run << " t = " << x.time;
        for (Muscle m : kAllMuscles) ASSERT_TRUE(std::isfinite(e->tension[m]));
        EXPECT_LT(e->w_OE_O.norm(), deg(1000)) << "run " << run << " t = " << x.time;
      }
  }
}

// Replacing the excitation mid-run (the closed-loop API) gives the run whose input switches at
// that time: the integrator is put back at the switch time, not left past it.
TEST(Dynamics, SetExcitationTakesEffectAtTheCurrentTime) {
  const MuscleActivations r0 = command(Side::Right, 0, 0), r1 = command(Side::Right, 15, -5);
  const MuscleActivations l0 = command(Side::Left, 0, 0), l1 = command(Side::Left, 15, -5);
  const double t_switch = 0.0507;
  const ExcitationFunction both = [&](double t, MuscleActivations& ur, MuscleActivations& ul) {
    ur = t < t_switch ? r0 : r1;
    ul = t < t_switch ? l0 : l1;
  };
  const auto one_run = simulate(test::default_model().right, test::default_model().left, both, 0.3, 10);
  Simulation sim(test::default_model().right, test::default_model().left, constant(r0, l0));
  // Let the integrator run ahead with a large step first (steady input), then switch.
  ASSERT_TRUE(sim.advance_to(0.02));
  ASSERT_TRUE(sim.advance_to(t_switch));
  sim.set_excitation(constant(r1, l1));
  ASSERT_TRUE(sim.advance_to(0.3));
  const TrajectorySample end = sim.sample();
  EXPECT_NEAR(end.right.pose.h, one_run.back().right.pose.h, deg(0.02));
  EXPECT_NEAR(end.right.pose.v, one_run.back().right.pose.v, deg(0.02));
  EXPECT_NEAR(end.left.pose.h, one_run.back().left.pose.h, deg(0.02));
}

// Pulse–step saccades whose widths are solved (each eye its own) land on their targets — both
// eyes, horizontal saccades of 5–30°, a vertical one and two obliques (one into the corner where
// the left eye's LR rises with its MR: reciprocal innervation picks the MR) — within 0.5° where the
// eye first stops, and drift less than 0.1° over the following 500 ms (issue #4).
TEST(Dynamics, PulseStepSaccadesLandOnTargetAndHold) {
  const OculomotorModel& model = test::default_model();
  for (const GazeDirection to : {GazeDirection{deg(5), 0}, GazeDirection{deg(10), 0}, GazeDirection{deg(20), 0},
                                 GazeDirection{deg(-30), 0}, GazeDirection{0, deg(10)}, GazeDirection{deg(30), deg(30)},
                                 GazeDirection{deg(-20), deg(15)}}) {
    PulseStep p;
    p.to = to;
    solve_pulses(model.right, model.left, p);
    const auto traj = simulate(model.right, model.left, make_pulse_step(model.right, model.left, p), 1.0, 1000);
    for (Side side : {Side::Right, Side::Left}) {
      const std::string what = std::string(side_name(side)) + " eye to (" + std::to_string(units::rad_to_deg(to.az)) +
                               ", " + std::to_string(units::rad_to_deg(to.el)) + ")";
      double peak = 0;
      size_t stop = 0;
      for (size_t i = 0; i < traj.size() && stop == 0; ++i) {
        const double speed = (side == Side::Right ? traj[i].right : traj[i].left).w_OE_O.norm();
        peak = std::max(peak, speed);
        if (peak > deg(20) && speed < deg(5)) stop = i;
      }
      ASSERT_GT(stop, 0u) << what << ": never stopped";
      ASSERT_LT(stop + 500, traj.size()) << what;
      const auto gaze = [&](size_t i) { return gaze_from_fick(side, (side == Side::Right ? traj[i].right : traj[i].left).pose); };
      EXPECT_NEAR(units::rad_to_deg(gaze(stop).az), units::rad_to_deg(to.az), 0.5) << what;
      EXPECT_NEAR(units::rad_to_deg(gaze(stop).el), units::rad_to_deg(to.el), 0.5) << what;
      const double drift = std::hypot(gaze(stop + 500).az - gaze(stop).az, gaze(stop + 500).el - gaze(stop).el);
      EXPECT_LT(units::rad_to_deg(drift), 0.1) << what << ": drift over 500 ms";
      EXPECT_LT(units::rad_to_deg(peak), 1000) << what;
    }
  }
}

// The burst height saturates with the amplitude (1 − exp(−A/9°)); a saturated setting gives 1.
TEST(Dynamics, BurstHeightSaturatesWithAmplitude) {
  PulseStep p;
  double previous = 0;
  for (double a : {1.0, 5.0, 9.0, 15.0, 30.0}) {
    p.to = GazeDirection{deg(a), 0};
    const double h = compute_burst_height(p);
    EXPECT_GT(h, previous) << a;
    EXPECT_LT(h, 1) << a;
    previous = h;
  }
  p.to = GazeDirection{deg(9), 0};
  EXPECT_NEAR(compute_burst_height(p), 1 - std::exp(-1.0), 1e-12);
  p.to = GazeDirection{deg(3), deg(4)};  // the vector amplitude: 5°
  EXPECT_NEAR(compute_burst_height(p), 1 - std::exp(-5.0 / 9.0), 1e-12);
  p.burst_angular_constant = 0;
  EXPECT_EQ(compute_burst_height(p), 1.0);
}

// During the pulse the agonist uses the burst reserve above the fixation range (the LR of a 30°
// abduction goes beyond 1, up to at most its ceiling 2.145), the antagonist is silenced towards
// 0, muscles of the silent (vertical) component go straight to their step; the step itself is the
// clinic's innervation, within [0, 1]. A palsied LR (cap 0.5) bursts to at most 0.5 · 2.145.
TEST(Dynamics, PulseUsesTheBurstReserveWithinEachMusclesCeiling) {
  const OculomotorModel& model = test::default_model();
  PulseStep p;
  p.to = GazeDirection{deg(30), 0};
  p.pulse_width = 0.05;
  const ExcitationFunction u = make_pulse_step(model.right, model.left, p);
  MuscleActivations start_r, start_l, pulse_r, pulse_l, step_r, step_l;
  u(0.0, start_r, start_l);
  u(0.03, pulse_r, pulse_l);
  u(0.1, step_r, step_l);
  const double h = compute_burst_height(p);
  EXPECT_NEAR(pulse_r[Muscle::LR], step_r[Muscle::LR] + h * (2.145 - step_r[Muscle::LR]), 1e-12);
  EXPECT_GT(pulse_r[Muscle::LR], 1.9);
  EXPECT_NEAR(pulse_r[Muscle::MR], step_r[Muscle::MR] * (1 - h), 1e-12);
  EXPECT_GT(pulse_l[Muscle::MR], 1.9);  // the left eye adducts: its MR is the agonist
  for (Muscle m : {Muscle::SR, Muscle::IR, Muscle::SO, Muscle::IO}) EXPECT_EQ(pulse_r[m], step_r[m]) << muscle_name(m);
  for (Muscle m : kAllMuscles) {
    EXPECT_GE(step_r[m], 0);
    EXPECT_LE(step_r[m], 1);
  }
  // The simulated activation follows the burst above 1 and comes back to the step.
  const auto traj = simulate(model.right, model.left, u, 0.3, 1000);
  double a_max = 0;
  for (const auto& x : traj) a_max = std::max(a_max, x.right.activation[Muscle::LR]);
  EXPECT_GT(a_max, 1.5);
  EXPECT_LE(a_max, 2.145 + 1e-9);
  EXPECT_NEAR(traj.back().right.activation[Muscle::LR], step_r[Muscle::LR], 1e-3);

  EyeModel palsied = model.right;
  palsied.muscles[Muscle::LR].activation_cap = 0.5;
  const ExcitationFunction up = make_pulse_step(palsied, model.left, p);
  up(0.03, pulse_r, pulse_l);
  EXPECT_LE(pulse_r[Muscle::LR], 0.5 * 2.145 + 1e-12);
  const ExcitationFunction full = [](double, MuscleActivations& r, MuscleActivations& l) {
    for (Muscle m : kAllMuscles) r[m] = l[m] = 0.1;
    r[Muscle::LR] = 5.0;  // beyond every ceiling: the dynamics clamps it
  };
  const auto clamped = simulate(palsied, model.left, full, 0.1, 1000);
  EXPECT_NEAR(clamped.back().right.activation[Muscle::LR], 0.5 * 2.145, 1e-3);
}

}  // namespace
}  // namespace eyesim
