// Static equilibrium (engine/src/solvers/statics.cpp): what a physiologist checks first — each muscle's
// direction of action, left/right mirror symmetry, rest position, monotone recruitment — plus the
// solver's own contract (convergence, analytic Hessian, no NaN).
#include "eyesim/engine/statics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;
using units::rad_to_deg;
constexpr double kPoseTolerance = 1e-9;  // rad; Newton stops at 1e-10 N·m with ~1e-2 N·m/rad stiffness

MuscleActivations uniform(double a) {
  MuscleActivations x;
  for (Muscle m : kAllMuscles) x[m] = a;
  return x;
}

// A balanced baseline: the activations closest to a uniform tonic level a0 that hold the eye in
// primary position. At a fixed pose the net torque is linear in the activations, τ = A·a + b, so
// the closest balanced vector is a0 - Aᵀ(AAᵀ)⁻¹(A·a0 + b). (The innervation issue builds the real
// minimum-effort law; this is only a test fixture.)
MuscleActivations balanced_baseline(const EyeModel& eye, double a0) {
  StaticsEvaluation ev0, ev1;
  evaluate_statics(eye, uniform(0), FickAngles{}, false, ev0);
  Eigen::Matrix<double, 3, 6> A;
  for (Muscle m : kAllMuscles) {
    MuscleActivations e = uniform(0);
    e[m] = 1;
    evaluate_statics(eye, e, FickAngles{}, false, ev1);
    A.col(static_cast<int>(m)) = ev1.torque_O - ev0.torque_O;
  }
  Eigen::Matrix<double, 6, 1> a = Eigen::Matrix<double, 6, 1>::Constant(a0);
  const Vec3 residual = A * a + ev0.torque_O;
  a -= A.transpose() * (A * A.transpose()).inverse() * residual;
  MuscleActivations out;
  for (Muscle m : kAllMuscles) out[m] = a[static_cast<int>(m)];
  return out;
}

TEST(Statics, BalancedBaselineHoldsPrimaryPosition) {
  const EyeModel& eye = test::default_model().right;
  const MuscleActivations base = balanced_baseline(eye, 0.2);
  for (Muscle m : kAllMuscles) {
    EXPECT_GT(base[m], 0.05);
    EXPECT_LT(base[m], 0.4);
  }
  const EquilibriumResult r = solve_equilibrium(eye, base);
  ASSERT_TRUE(r.converged());
  EXPECT_NEAR(r.pose.h, 0, kPoseTolerance);
  EXPECT_NEAR(r.pose.v, 0, kPoseTolerance);
  EXPECT_NEAR(r.pose.t, 0, kPoseTolerance);
}

struct Action {
  Muscle muscle;
  int h, v, t;  // expected sign of Δh (+adduction), Δv (+elevation), Δt (+intorsion); 0 = not checked
};
class DirectionOfAction : public ::testing::TestWithParam<std::tuple<Side, Action>> {};
INSTANTIATE_TEST_SUITE_P(
    Textbook, DirectionOfAction,
    ::testing::Combine(::testing::Values(Side::Right, Side::Left),
                       ::testing::Values(Action{Muscle::LR, -1, 0, 0}, Action{Muscle::MR, +1, 0, 0},
                                         Action{Muscle::SR, +1, +1, +1}, Action{Muscle::IR, +1, -1, -1},
                                         Action{Muscle::SO, -1, -1, +1}, Action{Muscle::IO, -1, +1, -1})),
    [](const auto& info) {
      return std::string(side_name(std::get<0>(info.param))) + "_" +
             std::string(muscle_name(std::get<1>(info.param).muscle));
    });

// Each muscle raised alone above a baseline that holds primary position moves the eye in its
// textbook directions: LR abducts; MR adducts; SR elevates, intorts and adducts; IR depresses,
// extorts and adducts; SO intorts, depresses and abducts; IO extorts, elevates and abducts.
// For the recti the primary action is also the largest rotation. (For the obliques we check only
// the signs: with the seed geometry the SO's torque at primary position is 8.5 mm vertical vs
// 7.5 mm torsional, so it depresses more than it intorts; docs/model.md §Directions of action.)
TEST_P(DirectionOfAction, MatchesTextbook) {
  const auto [side, action] = GetParam();
  const EyeModel& eye = test::default_model().eye(side);
  MuscleActivations a = balanced_baseline(eye, 0.2);
  a[action.muscle] += 0.1;
  const EquilibriumResult r = solve_equilibrium(eye, a);
  ASSERT_TRUE(r.converged()) << status_name(r.status);
  const double d[3] = {r.pose.h, r.pose.v, r.pose.t};
  const int expected[3] = {action.h, action.v, action.t};
  const char* names[3] = {"h (adduction)", "v (elevation)", "t (intorsion)"};
  // The SR's adduction is the one action too small to test by movement: its horizontal moment
  // arm at primary is 0.22 mm (2 % of the globe radius), and the coupled response of the other
  // muscles reverses the tiny movement (-0.09°). Its torque direction is checked instead.
  const bool sr_horizontal_by_torque = action.muscle == Muscle::SR;
  for (int k = 0; k < 3; ++k) {
    if (expected[k] == 0) continue;
    if (k == 0 && sr_horizontal_by_torque) {
      StaticsEvaluation ev;
      evaluate_statics(eye, a, FickAngles{}, false, ev);
      const Vec3 arm = ev.muscles[Muscle::SR].path.moment_arm_O;
      // + adduction is about +z for the right eye, -z for the left (head-frame axes).
      EXPECT_GT((side == Side::Right ? 1 : -1) * arm.z(), 0) << "SR moment arm " << arm.transpose();
      continue;
    }
    EXPECT_GT(expected[k] * d[k], 0) << names[k] << " = " << rad_to_deg(d[k]) << " deg";
  }
  if (action.muscle == Muscle::SO || action.muscle == Muscle::IO) return;
  const int primary = (action.muscle == Muscle::LR || action.muscle == Muscle::MR) ? 0 : 1;
  for (int k = 0; k < 3; ++k)
    if (k != primary) EXPECT_GT(std::abs(d[primary]), std::abs(d[k])) << names[primary] << " vs " << names[k];
}

// The same activations give the mirrored pose: identical anatomical angles on both eyes.
TEST(Statics, LeftRightMirrorSymmetry) {
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 100; ++i) {
    MuscleActivations a;
    for (Muscle m : kAllMuscles) a[m] = u(rng);
    const EquilibriumResult r = solve_equilibrium(test::default_model(), Side::Right, a);
    const EquilibriumResult l = solve_equilibrium(test::default_model(), Side::Left, a);
    ASSERT_TRUE(r.converged() && l.converged());
    EXPECT_NEAR(r.pose.h, l.pose.h, kPoseTolerance);
    EXPECT_NEAR(r.pose.v, l.pose.v, kPoseTolerance);
    EXPECT_NEAR(r.pose.t, l.pose.t, kPoseTolerance);
    EXPECT_NEAR(r.gaze.az, -l.gaze.az, kPoseTolerance);  // mirrored in the head frame
    for (Muscle m : kAllMuscles) {
      EXPECT_NEAR(r.muscles[m].tension.tension, l.muscles[m].tension.tension, 1e-9);
      const Vec3 ma = r.muscles[m].path.moment_arm_O, mb = l.muscles[m].path.moment_arm_O;
      // Torque is a pseudovector: the mirror maps (x, y, z) to (x, -y, -z).
      EXPECT_LT((Vec3(ma.x(), -ma.y(), -ma.z()) - mb).norm(), 1e-12);
    }
  }
}

// With every muscle relaxed the passive forces of muscles and tissue balance near primary
// position (the rest pose is printed; docs/model.md records it).
TEST(Statics, RelaxedEyeRestsNearPrimary) {
  const EquilibriumResult r = solve_equilibrium(test::default_model().right, uniform(0));
  ASSERT_TRUE(r.converged());
  EXPECT_TRUE(r.stable);
  EXPECT_LT(r.tissue.angle, deg(2));
  std::printf("relaxed rest pose: h %.2f v %.2f t %.2f deg\n", rad_to_deg(r.pose.h), rad_to_deg(r.pose.v),
              rad_to_deg(r.pose.t));
}

// Recruiting the LR abducts the eye monotonically, all the way to full activation.
TEST(Statics, LateralRectusRecruitmentAbductsMonotonically) {
  MuscleActivations a = uniform(0.1);
  double prev_h = 1;
  for (double lr = 0; lr <= 1.0 + 1e-12; lr += 0.05) {
    a[Muscle::LR] = std::min(lr, 1.0);
    const EquilibriumResult r = solve_equilibrium(test::default_model().right, a);
    ASSERT_TRUE(r.converged());
    EXPECT_LT(r.pose.h, prev_h) << "LR = " << lr;
    prev_h = r.pose.h;
  }
  EXPECT_LT(prev_h, deg(-30));  // a fully active LR abducts beyond 30°
}

// Co-contraction of the horizontal recti — raising LR and MR together so that their added
// torques cancel at the start pose (the null space of the horizontal torque; equal activations
// would not cancel, the MR being 7 % stronger) — stiffens the eye but barely moves it: less than
// 1° over the tonic range, below what a Hess screen resolves.
TEST(Statics, HorizontalCoContractionKeepsPosition) {
  const EyeModel& eye = test::default_model().right;
  MuscleActivations a = uniform(0.1);
  const EquilibriumResult start = solve_equilibrium(eye, a);
  ASSERT_TRUE(start.converged());
  // Torque per unit activation of each muscle at the start pose, along the vertical axis (z).
  auto torque_per_a = [&](Muscle m) {
    const MuscleState& s = start.muscles[m];
    return eye.muscles[m].max_isometric_force * s.tension.active_force_length * s.path.moment_arm_O.z();
  };
  const double ratio = -torque_per_a(Muscle::LR) / torque_per_a(Muscle::MR);  // Δa_MR per Δa_LR
  ASSERT_GT(ratio, 0.5);
  ASSERT_LT(ratio, 2.0);
  for (double d = 0.05; d <= 0.2 + 1e-12; d += 0.05) {
    MuscleActivations c = a;
    c[Muscle::LR] += d;
    c[Muscle::MR] += d * ratio;
    const EquilibriumResult r = solve_equilibrium(eye, c);
    ASSERT_TRUE(r.converged());
    EXPECT_LT(std::abs(r.pose.h - start.pose.h), deg(1.0)) << "co-contraction +" << d;
  }
}

// Convergence from primary position on 1,000 random activation vectors in [0,1]^6; no NaN.
TEST(Statics, ConvergesOnRandomActivations) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(0, 1);
  int worst_iterations = 0;
  for (int i = 0; i < 1000; ++i) {
    MuscleActivations a;
    for (Muscle m : kAllMuscles) a[m] = u(rng);
    for (Side side : {Side::Right, Side::Left}) {
      const EquilibriumResult r = solve_equilibrium(test::default_model(), side, a);
      ASSERT_TRUE(r.converged()) << "vector " << i << ": " << status_name(r.status);
      EXPECT_TRUE(r.stable);
      EXPECT_LE(r.residual, EquilibriumOptions{}.tolerance);
      EXPECT_TRUE(std::isfinite(r.pose.h) && std::isfinite(r.pose.v) && std::isfinite(r.pose.t));
      for (Muscle m : kAllMuscles) EXPECT_TRUE(std::isfinite(r.muscles[m].tension.tension));
      worst_iterations = std::max(worst_iterations, r.iterations);
    }
  }
  EXPECT_LE(worst_iterations, 15);
}

// Extreme corners of the activation cube (one agonist at 1, everything else 0) converge too.
TEST(Statics, ConvergesAtCornersOfTheActivationCube) {
  for (int bits = 0; bits < 64; ++bits) {
    MuscleActivations a;
    for (int k = 0; k < kNumMuscles; ++k) a.values[k] = (bits >> k) & 1 ? 1.0 : 0.0;
    const EquilibriumResult r = solve_equilibrium(test::default_model().right, a);
    EXPECT_TRUE(r.converged()) << "corner " << bits << ": " << status_name(r.status);
  }
}

// The net torque vanishes at the solution by both routes: Σ T·m + τ_tissue (what the solver
// tests) and the potential gradient in Fick angles (what Newton drives to zero).
TEST(Statics, SolutionBalancesTorqueByBothRoutes) {
  MuscleActivations a = uniform(0.15);
  a[Muscle::SR] = 0.5;
  a[Muscle::IO] = 0.4;
  const EquilibriumResult r = solve_equilibrium(test::default_model().right, a);
  ASSERT_TRUE(r.converged());
  StaticsEvaluation ev;
  evaluate_statics(test::default_model().right, a, r.pose, false, ev);
  EXPECT_LT(ev.torque_O.norm(), 1e-10);
  EXPECT_LT(ev.gradient.norm(), 1e-10);
}

TEST(Statics, HessianMatchesFiniteDifferencesOfGradient) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr double h = 1e-6;
  for (int i = 0; i < 50; ++i) {
    MuscleActivations a;
    for (Muscle m : kAllMuscles) a[m] = u(rng);
    const FickAngles q = test::random_pose(rng, 35);
    StaticsEvaluation ev, ep, em;
    evaluate_statics(test::default_model().right, a, q, true, ev);
    for (int k = 0; k < 3; ++k) {
      FickAngles qp = q, qm = q;
      double* p[3] = {&qp.h, &qp.v, &qp.t};
      double* m[3] = {&qm.h, &qm.v, &qm.t};
      *p[k] += h;
      *m[k] -= h;
      evaluate_statics(test::default_model().right, a, qp, false, ep);
      evaluate_statics(test::default_model().right, a, qm, false, em);
      const Vec3 fd = (ep.gradient - em.gradient) / (2 * h);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(ev.hessian(j, k), fd[j], 1e-7 * (1 + std::abs(fd[j])));
    }
  }
}

TEST(Statics, WarmStartConvergesFaster) {
  MuscleActivations a = uniform(0.1);
  a[Muscle::MR] = 0.6;
  const EquilibriumResult cold = solve_equilibrium(test::default_model().right, a);
  a[Muscle::MR] = 0.61;
  const EquilibriumResult warm = solve_equilibrium(test::default_model().right, a, {}, &cold.pose);
  ASSERT_TRUE(cold.converged() && warm.converged());
  EXPECT_LT(warm.iterations, cold.iterations);
}

// Activations may reach the tetanic force (burst_reserve, 2.145 in the default model: a burst's
// level, held still) but not beyond, nor below 0.
TEST(Statics, ActivationBeyondTheTetanicForceIsAnInputError) {
  MuscleActivations a = uniform(0.1);
  a[Muscle::SO] = 1.5;
  EXPECT_TRUE(solve_equilibrium(test::default_model().right, a).converged());
  a[Muscle::SO] = 2.2;
  try {
    solve_equilibrium(test::default_model().right, a);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "activation.SO");
    EXPECT_NE(std::string(e.what()).find("[0, 2.145]"), std::string::npos) << e.what();
  }
  a[Muscle::SO] = -0.1;
  EXPECT_THROW(solve_equilibrium(test::default_model().right, a), InputError);
  a[Muscle::SO] = std::nan("");
  EXPECT_THROW(solve_equilibrium(test::default_model().right, a), InputError);
}

// Non-convergence is a status, not an exception: an iteration cap of 1 cannot converge from
// primary position for a strongly eccentric target.
TEST(Statics, NonConvergenceIsReported) {
  MuscleActivations a = uniform(0.0);
  a[Muscle::LR] = 1.0;
  EquilibriumOptions opt;
  opt.max_iterations = 1;
  const EquilibriumResult r = solve_equilibrium(test::default_model().right, a, opt);
  EXPECT_EQ(r.status, EquilibriumStatus::MaxIterations);
  EXPECT_GT(r.residual, opt.tolerance);
  EXPECT_TRUE(std::isfinite(r.pose.h));
}

// EquilibriumResult::hessian is the Hessian of the solver's last evaluation: bit for bit what
// evaluate_statics gives at the returned pose (the Hess search reads it instead of evaluating again).
TEST(Statics, ResultHessianIsTheStaticsHessianAtThePoseBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 50; ++i) {
    MuscleActivations a;
    for (Muscle m : kAllMuscles) a[m] = u(rng);
    for (Side side : {Side::Right, Side::Left}) {
      const EyeModel& eye = test::default_model().eye(side);
      const FickAngles guess{0.1 * u(rng), -0.1 * u(rng), 0.0};
      const EquilibriumResult r = solve_equilibrium(eye, a, {}, i % 2 ? &guess : nullptr);
      StaticsEvaluation ev;
      evaluate_statics(eye, a, r.pose, true, ev);
      for (int j = 0; j < 9; ++j) EXPECT_EQ(r.hessian.data()[j], ev.hessian.data()[j]) << "vector " << i << " entry " << j;
      EXPECT_NE(r.hessian.norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace eyesim
