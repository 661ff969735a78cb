// Orbital tissue (engine/src/plant/orbital_tissue.cpp): the seed's eq. 3 law, its direction, and the
// potential-energy derivatives used by statics.
#include "eyesim/engine/orbital_tissue.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;

// P = k_p·e + k_c·1e-4·e³ in grams at the globe surface (e in degrees), times the radius.
TEST(OrbitalTissue, SeedEquationThreeAtTwentyDegrees) {
  const EyeModel& eye = test::default_model().right;
  const double expected_g = 0.32 * 20 + 1.56e-4 * 20 * 20 * 20;
  const double torque = compute_tissue_torque(eye.tissue, deg(20));
  EXPECT_NEAR(units::N_to_gf(torque / eye.globe_radius), expected_g, 1e-12);
}

class TissueBothEyes : public ::testing::TestWithParam<Side> {};
INSTANTIATE_TEST_SUITE_P(Sides, TissueBothEyes, ::testing::Values(Side::Right, Side::Left),
                         [](const auto& info) { return std::string(side_name(info.param)); });

// The torque points back towards primary position about the rotation axis, and the
// generalized force from the potential equals Jᵀ·torque (two routes to one number).
TEST_P(TissueBothEyes, RestoringTorqueAndPotentialGradientAgree) {
  const EyeModel& eye = test::default_model().eye(GetParam());
  std::mt19937 rng(41);
  for (int i = 0; i < 200; ++i) {
    const FickAngles q = test::random_pose(rng, 45);
    const Mat3 R = compute_R_OE(eye.side, q);
    const OrbitalTissueLoad load = compute_orbital_tissue(eye, q, R);
    const Eigen::AngleAxisd aa(R);
    EXPECT_NEAR(load.angle, aa.angle(), 1e-12);
    EXPECT_NEAR(load.torque_O.dot(aa.axis()), -load.torque_magnitude, 1e-15);
    const Mat3 J = compute_angular_velocity_jacobian(eye.side, q);
    EXPECT_LT((load.dU_dq + J.transpose() * load.torque_O).norm(), 1e-15);
  }
}

TEST_P(TissueBothEyes, HessianMatchesFiniteDifferencesIncludingPrimaryPosition) {
  const EyeModel& eye = test::default_model().eye(GetParam());
  std::mt19937 rng(42);
  std::vector<FickAngles> poses = {FickAngles{}, FickAngles{1e-5, -2e-5, 1e-5}};
  for (int i = 0; i < 100; ++i) poses.push_back(test::random_pose(rng, 45));
  constexpr double h = 1e-6;
  for (const FickAngles& q : poses) {
    const OrbitalTissueLoad load = compute_orbital_tissue(eye, q);
    for (int k = 0; k < 3; ++k) {
      FickAngles qp = q, qm = q;
      double* p[3] = {&qp.h, &qp.v, &qp.t};
      double* m[3] = {&qm.h, &qm.v, &qm.t};
      *p[k] += h;
      *m[k] -= h;
      const OrbitalTissueLoad lp = compute_orbital_tissue(eye, qp), lm = compute_orbital_tissue(eye, qm);
      EXPECT_NEAR(load.dU_dq[k], (lp.potential - lm.potential) / (2 * h), 1e-12);
      const Vec3 fd = (lp.dU_dq - lm.dU_dq) / (2 * h);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(load.d2U_dq2(j, k), fd[j], 1e-9);
    }
  }
  // At primary position the stiffness is k_linear about every axis.
  const OrbitalTissueLoad primary = compute_orbital_tissue(eye, FickAngles{});
  EXPECT_LT((primary.d2U_dq2 - eye.tissue.k_linear * Mat3::Identity()).norm(), 1e-15);
  EXPECT_EQ(primary.dU_dq.norm(), 0.0);
}

}  // namespace
}  // namespace eyesim
