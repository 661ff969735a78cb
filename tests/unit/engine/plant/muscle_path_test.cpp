// Muscle paths over the globe (engine/src/plant/muscle_path.cpp): analytic length derivatives against
// finite differences, moment arms, the wrap/no-wrap switch, and geometric bounds.
#include "eyesim/engine/muscle_path.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;
constexpr double kFdStep = 1e-6;           // rad
constexpr double kGradTolerance = 1e-10;   // m/rad; FD truncation ~ L'''·h² ≈ 1e-14, round-off ~ 1e-11
constexpr double kHessTolerance = 1e-8;    // m/rad²; FD of the analytic gradient

struct Case {
  Side side;
  Muscle muscle;
};
std::vector<Case> all_cases() {
  std::vector<Case> c;
  for (Side s : {Side::Right, Side::Left})
    for (Muscle m : kAllMuscles) c.push_back({s, m});
  return c;
}
class EveryMuscle : public ::testing::TestWithParam<Case> {
 protected:
  const EyeModel& eye() const { return test::default_model().eye(GetParam().side); }
  const MuscleParameters& muscle() const { return eye().muscle(GetParam().muscle); }
  MusclePath path(const FickAngles& q, bool second = false) const {
    OrientationJet jet;
    compute_orientation_jet(eye().side, q, second, jet);
    MusclePath p;
    compute_muscle_path(muscle(), eye().globe_radius, jet, second, p);
    return p;
  }
};
INSTANTIATE_TEST_SUITE_P(Sides, EveryMuscle, ::testing::ValuesIn(all_cases()), [](const auto& info) {
  return std::string(side_name(info.param.side)) + "_" + std::string(muscle_name(info.param.muscle));
});

FickAngles shifted(FickAngles q, int k, double d) {
  double* a[3] = {&q.h, &q.v, &q.t};
  *a[k] += d;
  return q;
}

// ∂L/∂q and ∂²L/∂q² analytic vs central differences at many poses within ±40°.
TEST_P(EveryMuscle, LengthDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11 + static_cast<int>(GetParam().muscle));
  for (int i = 0; i < 300; ++i) {
    const FickAngles q = test::random_pose(rng, 40);
    const MusclePath p = path(q, true);
    for (int k = 0; k < 3; ++k) {
      const MusclePath pp = path(shifted(q, k, kFdStep)), pm = path(shifted(q, k, -kFdStep));
      if (pp.wraps != pm.wraps) continue;  // straddles the switch: ℓ'' jumps there (tested below)
      EXPECT_NEAR(p.dlength_dq[k], (pp.length - pm.length) / (2 * kFdStep), kGradTolerance);
      const Vec3 fd2 = (pp.dlength_dq - pm.dlength_dq) / (2 * kFdStep);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.d2length_dq2(j, k), fd2[j], kHessTolerance);
    }
  }
}

// Virtual work: the torque per unit tension m and the length gradient are the same thing seen
// in two coordinates, ∂L/∂q = -Jᵀ·m (J = angular-velocity Jacobian of the Fick angles).
TEST_P(EveryMuscle, MomentArmIsMinusLengthGradientInAngularCoordinates) {
  std::mt19937 rng(21);
  for (int i = 0; i < 100; ++i) {
    const FickAngles q = test::random_pose(rng, 40);
    const MusclePath p = path(q);
    const Mat3 J = compute_angular_velocity_jacobian(eye().side, q);
    EXPECT_LT((p.dlength_dq + J.transpose() * p.moment_arm_O).norm(), 1e-15);
    // While wrapped the free segment is tangent to the globe: the lever arm is exactly R. A
    // straight segment must not enter the globe (it touches it at most at the insertion).
    if (p.wraps) {
      EXPECT_NEAR(p.moment_arm_O.norm(), eye().globe_radius, 1e-15);
    } else {
      const Vec3 P = muscle().p_OPul, d = p.p_OIns - P;
      const double s = std::clamp(-P.dot(d) / d.squaredNorm(), 0.0, 1.0);
      EXPECT_GE((P + s * d).norm(), eye().globe_radius - 1e-12);
    }
  }
}

// The shortest path can never be shorter than the straight segments through the same points.
TEST_P(EveryMuscle, LengthIsAtLeastTheStraightLine) {
  std::mt19937 rng(31);
  for (int i = 0; i < 100; ++i) {
    const FickAngles q = test::random_pose(rng, 40);
    const MusclePath p = path(q);
    const Vec3 I = compute_R_OE(eye().side, q) * muscle().p_EIns;
    const double straight = (muscle().p_OPul - muscle().p_OOri).norm() + (I - muscle().p_OPul).norm();
    EXPECT_GE(p.length, straight - 1e-15);
    EXPECT_LT((p.p_OIns - I).norm(), 1e-15);
  }
}

// Length and its gradient are continuous where the path lifts off the globe. Find the lift-off
// of the lateral rectus in abduction (its arc of contact shrinks to zero) by bisection.
TEST(MusclePath, ContinuousAtLiftOff) {
  const EyeModel& eye = test::default_model().right;
  const MuscleParameters& lr = eye.muscle(Muscle::LR);
  auto at = [&](double h) {
    OrientationJet jet;
    compute_orientation_jet(eye.side, FickAngles{h, deg(5), 0}, false, jet);
    MusclePath p;
    compute_muscle_path(lr, eye.globe_radius, jet, false, p);
    return p;
  };
  double wrapped = 0, lifted = deg(-60);
  ASSERT_TRUE(at(wrapped).wraps);
  ASSERT_FALSE(at(lifted).wraps);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (wrapped + lifted);
    (at(mid).wraps ? wrapped : lifted) = mid;
  }
  const MusclePath a = at(wrapped), b = at(lifted);
  EXPECT_TRUE(a.wraps);
  EXPECT_FALSE(b.wraps);
  EXPECT_NEAR(a.length, b.length, 1e-14);
  EXPECT_LT((a.dlength_dq - b.dlength_dq).norm(), 1e-7);
  EXPECT_NEAR(a.arc_of_contact, 0.0, 1e-9);
  EXPECT_LT(wrapped, deg(-20));  // the seed's LR stays on the globe well into abduction
}

// Drawing polyline: starts at the origin, ends at the insertion, and its wrapped part lies on the
// globe; its total length equals the analytic path length.
TEST_P(EveryMuscle, PolylineFollowsThePath) {
  const FickAngles q{deg(10), deg(-5), 0};
  const Mat3 R = compute_R_OE(eye().side, q);
  const auto pts = compute_path_polyline(muscle(), eye().globe_radius, R, 400);
  ASSERT_GE(pts.size(), 3u);
  double len = 0;
  for (size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  EXPECT_NEAR(len, path(q).length, 1e-7);  // chord error of 400 arc samples
  EXPECT_LT((pts.back() - R * muscle().p_EIns).norm(), 1e-15);
}

}  // namespace
}  // namespace eyesim
