// Minimum-effort innervation (engine/src/solvers/innervation.cpp, box_qp.cpp, innervation_ipopt.cpp):
// the fast active-set path against Ipopt, optimality certificates, unreachable targets,
// reciprocal innervation, free torsion, thread safety and option errors.
#include "eyesim/engine/innervation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "../../../../engine/src/solvers/box_qp.hpp"
#include "eyesim/engine/statics.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;
constexpr double kActivationAgreement = 1e-6;  // the fast-path vs Ipopt goal
constexpr double kTorqueTolerance = 1e-12;     // N·m; the active-set solution is exact

InnervationOptions with(InnervationObjective o, InnervationSolver s) {
  InnervationOptions opt;
  opt.objective = o;
  opt.solver = s;
  if (o == InnervationObjective::Weighted) opt.weights = {{1.0, 1.2, 0.7, 1.5, 2.0, 0.5}};
  return opt;
}

// The clinic's fast path agrees with the solver of record (Ipopt) across the ±40° field, for
// every quadratic objective, on both eyes. Unreachable poses must be unreachable for both.
TEST(Innervation, ActiveSetAgreesWithIpoptOverTheField) {
  int compared = 0;
  for (Side side : {Side::Right, Side::Left}) {
    const EyeModel& eye = test::default_model().eye(side);
    for (auto obj : {InnervationObjective::Effort, InnervationObjective::Weighted, InnervationObjective::Tonic}) {
      for (double h = -40; h <= 40; h += 10) {
        for (double v = -40; v <= 40; v += 10) {
          const FickAngles q = compute_listing_pose(deg(h), deg(v));
          InnervationOptions fast = with(obj, InnervationSolver::ActiveSet), slow = with(obj, InnervationSolver::Ipopt);
          fast.find_nearest_if_unreachable = slow.find_nearest_if_unreachable = false;
          const InnervationResult a = min_effort_innervation(eye, q, fast);
          const InnervationResult b = min_effort_innervation(eye, q, slow);
          SCOPED_TRACE(std::string(objective_name(obj)) + " h=" + std::to_string(h) + " v=" + std::to_string(v));
          ASSERT_EQ(a.status, b.status) << a.solver_status << " vs " << b.solver_status;
          if (!a.solved()) continue;
          ++compared;
          EXPECT_LE(a.residual, kTorqueTolerance);
          for (Muscle m : kAllMuscles) EXPECT_NEAR(a.activations[m], b.activations[m], kActivationAgreement);
        }
      }
    }
  }
  EXPECT_GT(compared, 300);  // most of the field is reachable
}

// KKT certificate of the fast QP, independent of Ipopt: with multipliers λ, each activation is
// the clamp of c − W⁻¹Aᵀλ to its bounds, and the torque balance holds (random problems).
TEST(Innervation, BoxQpSatisfiesKktOnRandomProblems) {
  std::mt19937 rng(81);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  int feasible = 0, infeasible = 0;
  for (int k = 0; k < 2000; ++k) {
    detail::BoxQp qp;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) qp.A(i, j) = 0.01 * n(rng);
    for (int j = 0; j < 6; ++j) {
      qp.w[j] = u(rng);
      qp.c[j] = 0.3 * u(rng);
      qp.lo[j] = 0;
      qp.hi[j] = u(rng);
    }
    detail::Vec6 a0;
    for (int j = 0; j < 6; ++j) a0[j] = (k % 3 == 0 ? 1.6 : 1.0) * qp.hi[j] * u(rng);  // 1/3 may be infeasible
    qp.r = qp.A * a0;
    const detail::BoxQpResult r = detail::solve_box_qp(qp, 1e-14);
    const bool truly_feasible = (a0.array() <= qp.hi.array()).all();
    if (truly_feasible) EXPECT_TRUE(r.feasible) << k;  // a witness exists
    if (!r.feasible) {
      ++infeasible;
      continue;
    }
    ++feasible;
    ASSERT_TRUE(r.converged) << k;
    EXPECT_LE(r.residual, 1e-14);
    const detail::Vec6 unclamped = qp.c - (qp.A.transpose() * r.lambda).cwiseQuotient(qp.w);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(r.a[j], std::clamp(unclamped[j], qp.lo[j], qp.hi[j]), 1e-12);
  }
  EXPECT_GT(feasible, 1000);
  EXPECT_GT(infeasible, 50);
}

// solve_box_qp runs the exact zonotope test only for a dual that has not converged after a few
// iterations (a converged dual proves feasibility). Its verdict must still be the test's, on
// feasible and infeasible problems alike, and on problems near the zonotope's boundary.
TEST(Innervation, BoxQpFeasibilityIsTheZonotopeTestsVerdict) {
  std::mt19937 rng(4242);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0.2, 1.0), scale(0.9, 1.1);
  int feasible = 0, infeasible = 0;
  for (int k = 0; k < 3000; ++k) {
    detail::BoxQp qp;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) qp.A(i, j) = 0.01 * n(rng);
    detail::Vec6 a0;
    for (int j = 0; j < 6; ++j) {
      qp.w[j] = u(rng);
      qp.c[j] = 0.3 * u(rng);
      qp.lo[j] = 0;
      qp.hi[j] = u(rng);
      a0[j] = qp.hi[j] * (k % 2 ? scale(rng) : u(rng));  // odd k: around the box's corner, often just outside
    }
    qp.r = qp.A * a0;
    const double tol = 1e-14;
    bool degenerate = false;
    const bool exact_infeasible = detail::zonotope_violation(qp.A, qp.r, qp.lo, qp.hi, &degenerate) > tol && !degenerate;
    const detail::BoxQpResult r = detail::solve_box_qp(qp, tol);
    if (exact_infeasible) {
      EXPECT_FALSE(r.feasible) << k;
      EXPECT_FALSE(r.converged) << k;
      EXPECT_EQ(r.iterations, 0) << k;
      EXPECT_EQ(r.a, detail::Vec6::Zero()) << k;
      ++infeasible;
    } else {
      EXPECT_TRUE(r.feasible || (degenerate && !r.converged)) << k;
      ++feasible;
    }
  }
  EXPECT_GT(feasible, 500);
  EXPECT_GT(infeasible, 500);
}

// Applying the answer to the plant holds the eye at the target (the torque is exactly zero there).
TEST(Innervation, AnswerHoldsTheTargetInStatics) {
  const EyeModel& eye = test::default_model().right;
  for (double h : {-25.0, 0.0, 20.0})
    for (double v : {-20.0, 10.0}) {
      const FickAngles q = compute_listing_pose(deg(h), deg(v));
      const InnervationResult r = min_effort_innervation(eye, q);
      ASSERT_TRUE(r.solved());
      EquilibriumOptions tight;
      tight.tolerance = 1e-13;  // N·m: statics must be solved tighter than the 1e-8 rad checked here
      const EquilibriumResult e = solve_equilibrium(eye, r.activations, tight);
      ASSERT_TRUE(e.converged());
      EXPECT_NEAR(e.pose.h, q.h, 1e-8);
      EXPECT_NEAR(e.pose.v, q.v, 1e-8);
      EXPECT_NEAR(e.pose.t, q.t, 1e-8);
      for (Muscle m : kAllMuscles) EXPECT_NEAR(e.muscles[m].tension.tension, r.tensions[m], 1e-9);
    }
}

// Sherrington's reciprocal innervation emerges: from 30° abduction to 30° adduction the LR
// activation falls and the MR activation rises, monotonically (right eye, primary elevation).
TEST(Innervation, ReciprocalInnervationAlongAHorizontalSweep) {
  for (auto obj : {InnervationObjective::Effort, InnervationObjective::Tonic}) {
    double prev_lr = 2, prev_mr = -1;
    double first_lr = 0, last_lr = 0, first_mr = 0, last_mr = 0;
    for (double h = -30; h <= 30 + 1e-9; h += 2.5) {
      InnervationOptions o;
      o.objective = obj;
      const InnervationResult r = min_effort_innervation(test::default_model().right, FickAngles{deg(h), 0, 0}, o);
      ASSERT_TRUE(r.solved()) << h;
      const double lr = r.activations[Muscle::LR], mr = r.activations[Muscle::MR];
      EXPECT_LE(lr, prev_lr + 1e-12) << objective_name(obj) << " h=" << h;
      EXPECT_GE(mr, prev_mr - 1e-12) << objective_name(obj) << " h=" << h;
      if (h == -30) first_lr = lr, first_mr = mr;
      last_lr = lr, last_mr = mr;
      prev_lr = lr, prev_mr = mr;
    }
    EXPECT_GT(first_lr - last_lr, 0.3);
    EXPECT_GT(last_mr - first_mr, 0.3);
  }
}

// The nearest reachable pose is the cell plain bisection from [0, 1] ends in (the search the cell
// guess replaced in session 9, written out here as it was): bit for bit the same reach fraction,
// over palsied eyes and targets in every direction, most of them out of reach.
double plain_bisection_fraction(const EyeModel& eye, const FickAngles& target, double tol) {
  detail::Vec6 caps;
  for (Muscle m : kAllMuscles) caps[static_cast<int>(m)] = eye.muscles[m].activation_cap;
  auto feasible = [&](double s) {
    const TorqueBalance tb = compute_torque_balance(eye, FickAngles{s * target.h, s * target.v, s * target.t});
    bool degenerate = false;
    const double v = detail::zonotope_violation(tb.A, -tb.b, detail::Vec6::Zero(), caps, &degenerate);
    return v <= tol || degenerate;
  };
  const double span = std::max({std::abs(target.h), std::abs(target.v), std::abs(target.t)});
  double lo = 0, hi = 1;
  while ((hi - lo) * span > deg(0.01)) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(Innervation, NearestReachablePoseIsPlainBisectionsCell) {
  int unreachable = 0;
  for (const auto& [muscle, cap] : {std::pair{Muscle::LR, 0.02}, std::pair{Muscle::LR, 0.15}, std::pair{Muscle::MR, 0.1},
                                    std::pair{Muscle::SR, 0.05}, std::pair{Muscle::SO, 0.0}, std::pair{Muscle::IO, 0.3}}) {
    EyeModel eye = test::default_model().right;
    eye.muscles[muscle].activation_cap = cap;
    for (int k = 0; k < 16; ++k) {
      const double dir = 2 * M_PI * k / 16;
      for (const double ecc : {25.0, 38.0, 50.0}) {
        const FickAngles target{deg(ecc) * std::cos(dir), deg(ecc) * std::sin(dir), deg(2.0 * (k % 3) - 2.0)};
        const InnervationResult r = min_effort_innervation(eye, target);
        if (r.status != InnervationStatus::Unreachable || !r.has_nearest) continue;
        ++unreachable;
        EXPECT_EQ(r.reach_fraction, plain_bisection_fraction(eye, target, InnervationOptions{}.tolerance))
            << muscle_name(muscle) << " cap " << cap << " dir " << k << " ecc " << ecc;
      }
    }
  }
  EXPECT_GT(unreachable, 100);
}

// A cap too low (a near-complete lateral-rectus palsy) makes far abduction unreachable: the answer says so and
// returns the most eccentric reachable pose on the way, within the caps, holding it exactly.
TEST(Innervation, UnreachableTargetReturnsTheNearestReachablePose) {
  EyeModel eye = test::default_model().right;
  // (Pure optimisation still abducts a palsied eye to ~30° with the obliques and vertical recti,
  // which is why the Hess procedure drives the patient with the healthy eye's innervation.)
  eye.muscles[Muscle::LR].activation_cap = 0.02;
  const FickAngles target{deg(-40), 0, 0};
  const InnervationResult r = min_effort_innervation(eye, target);
  EXPECT_EQ(r.status, InnervationStatus::Unreachable);
  ASSERT_TRUE(r.has_nearest);
  EXPECT_GT(r.reach_fraction, 0.05);
  EXPECT_LT(r.reach_fraction, 1.0);
  EXPECT_NEAR(r.pose.h, r.reach_fraction * target.h, 1e-12);
  EXPECT_LE(r.activations[Muscle::LR], 0.02 + 1e-15);
  EXPECT_NEAR(r.activations[Muscle::LR], 0.02, 1e-6);  // the paretic muscle is at its cap
  EXPECT_LE(r.residual, kTorqueTolerance);
  // Just beyond the nearest pose nothing holds the eye.
  const FickAngles beyond{(r.reach_fraction + 0.002) * target.h, 0, 0};
  InnervationOptions strict;
  strict.find_nearest_if_unreachable = false;
  EXPECT_EQ(min_effort_innervation(eye, beyond, strict).status, InnervationStatus::Unreachable);
  // Ipopt agrees that the target itself is out of reach.
  InnervationOptions ip = strict;
  ip.solver = InnervationSolver::Ipopt;
  EXPECT_EQ(min_effort_innervation(eye, target, ip).status, InnervationStatus::Unreachable);
}

// Free torsion: the chosen torsion minimises the effort; nearby torsions cost more.
TEST(Innervation, FreeTorsionMinimisesEffort) {
  const EyeModel& eye = test::default_model().right;
  const GazeDirection g{deg(20), deg(15)};
  const InnervationResult r = innervate_gaze(eye, g, TorsionRule::Free);
  ASSERT_TRUE(r.solved());
  for (double dt : {-0.5, 0.5}) {
    const InnervationResult x = innervate_gaze(eye, g, TorsionRule::Fixed, {}, r.pose.t + deg(dt));
    ASSERT_TRUE(x.solved());
    EXPECT_GT(x.objective, r.objective);
  }
}

// The metabolic objective (Ipopt, non-convex: a local minimum from the effort answer) never
// costs more metabolic energy than the minimum-effort answer.
TEST(Innervation, MetabolicObjectiveIsNoWorseThanEffort) {
  const EyeModel& eye = test::default_model().right;
  for (double h : {-20.0, 0.0, 25.0}) {
    const FickAngles q = compute_listing_pose(deg(h), deg(10));
    const InnervationResult e = min_effort_innervation(eye, q);
    InnervationOptions m;
    m.objective = InnervationObjective::Metabolic;
    const InnervationResult r = min_effort_innervation(eye, q, m);
    ASSERT_TRUE(r.solved() && e.solved()) << r.solver_status;
    EXPECT_EQ(r.solver, "ipopt");
    EXPECT_LE(r.metabolic_rate, e.metabolic_rate + 1e-9);
    EXPECT_LE(r.residual, 1e-9);
  }
}

// Two threads solving different eyes at the same time (each with its own IpoptApplication) give
// exactly what one thread gives.
TEST(Innervation, ThreadsGiveTheSameAnswers) {
  const OculomotorModel& model = test::default_model();
  std::vector<FickAngles> poses;
  for (double h = -20; h <= 20; h += 10) poses.push_back(compute_listing_pose(deg(h), deg(5)));
  InnervationOptions o;
  o.solver = InnervationSolver::Ipopt;
  auto run = [&](Side s) {
    std::vector<MuscleActivations> out;
    for (const auto& q : poses) out.push_back(min_effort_innervation(model, s, q, o).activations);
    return out;
  };
  const auto right_serial = run(Side::Right), left_serial = run(Side::Left);
  std::vector<MuscleActivations> right_par, left_par;
  std::thread t1([&] { right_par = run(Side::Right); });
  std::thread t2([&] { left_par = run(Side::Left); });
  t1.join();
  t2.join();
  EXPECT_EQ(right_serial, right_par);
  EXPECT_EQ(left_serial, left_par);
  // And the mirror: the same anatomical pose needs the same activations on both eyes.
  for (size_t i = 0; i < poses.size(); ++i)
    for (Muscle m : kAllMuscles) EXPECT_NEAR(right_serial[i][m], left_serial[i][m], 1e-7);
}

TEST(Innervation, BadOptionsAreInputErrors) {
  InnervationOptions o;
  o.objective = InnervationObjective::Weighted;
  o.weights[Muscle::IO] = 0;
  try {
    min_effort_innervation(test::default_model().right, FickAngles{});
    min_effort_innervation(test::default_model().right, FickAngles{}, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "weights.IO");
  }
  InnervationOptions t;
  t.tonic_level = 1.5;
  EXPECT_THROW(min_effort_innervation(test::default_model().right, FickAngles{}, t), InputError);
  InnervationOptions met;
  met.objective = InnervationObjective::Metabolic;
  met.solver = InnervationSolver::ActiveSet;
  EXPECT_THROW(min_effort_innervation(test::default_model().right, FickAngles{}, met), InputError);
}

// compute_metabolic_rate = false (the Hess procedure) skips the metabolic rate and nothing else:
// every other field bit for bit, over the field, reachable and not, Listing and fixed torsion.
TEST(Innervation, WithoutTheMetabolicRateEveryOtherFieldIsTheSame) {
  EyeModel weak = test::default_model().right;
  weak.muscles[Muscle::LR].activation_cap = 0.05;
  InnervationOptions with_rate = clinic_innervation_law();
  InnervationOptions without = with_rate;
  without.compute_metabolic_rate = false;
  int unreachable = 0;
  const EyeModel* const eyes[] = {&test::default_model().right, &weak};
  for (const EyeModel* eye : eyes)
    for (double h = -45; h <= 45; h += 15)
      for (double v = -30; v <= 30; v += 15)
        for (int fixed = 0; fixed < 2; ++fixed) {
          const GazeDirection g{deg(h), deg(v)};
          const TorsionRule rule = fixed ? TorsionRule::Fixed : TorsionRule::Listing;
          const InnervationResult a = innervate_gaze(*eye, g, rule, with_rate, deg(3));
          const InnervationResult b = innervate_gaze(*eye, g, rule, without, deg(3));
          const std::string at = std::to_string(h) + ", " + std::to_string(v);
          EXPECT_EQ(a.status, b.status) << at;
          unreachable += a.status == InnervationStatus::Unreachable;
          EXPECT_EQ(a.solver_status, b.solver_status) << at;
          EXPECT_EQ(a.pose.h, b.pose.h) << at;
          EXPECT_EQ(a.pose.v, b.pose.v) << at;
          EXPECT_EQ(a.pose.t, b.pose.t) << at;
          EXPECT_EQ(a.residual, b.residual) << at;
          EXPECT_EQ(a.objective, b.objective) << at;
          EXPECT_EQ(a.reach_fraction, b.reach_fraction) << at;
          for (Muscle m : kAllMuscles) {
            EXPECT_EQ(a.activations[m], b.activations[m]) << at;
            EXPECT_EQ(a.tensions[m], b.tensions[m]) << at;
          }
          EXPECT_EQ(b.metabolic_rate, 0.0) << at;
          if (a.solved() || a.has_nearest) EXPECT_GT(a.metabolic_rate, 0.0) << at;
        }
  EXPECT_GT(unreachable, 0);  // the weak LR's far abduction
}

}  // namespace
}  // namespace eyesim
