// Frames, Fick angles, Listing's law and the left/right mirror (engine/src/plant/frames.cpp).
#include "eyesim/engine/frames.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;
constexpr double kRotationTolerance = 1e-13;  // matrix entries; products of a few rotations
constexpr double kAngleTolerance = 1e-12;     // rad, after a round trip through a matrix
constexpr double kFdStep = 1e-6;              // rad
constexpr double kFdTolerance = 1e-9;         // central differences: O(h²) ≈ 1e-12 plus round-off / h

Mat3 mirror(const Mat3& m) {
  const Mat3 S = Vec3(-1, 1, 1).asDiagonal();
  return S * m * S;
}

class FramesBothEyes : public ::testing::TestWithParam<Side> {};
INSTANTIATE_TEST_SUITE_P(Sides, FramesBothEyes, ::testing::Values(Side::Right, Side::Left),
                         [](const auto& info) { return std::string(side_name(info.param)); });

// The Fick sequence is a product of rotations about head-vertical, then the carried horizontal,
// then the line of sight: compare with Eigen's angle-axis product (an independent route).
TEST(Frames, RightEyeFickMatchesDirectProductOfRotations) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const FickAngles q = test::random_pose(rng, 60);
    const Mat3 expected = (Eigen::AngleAxisd(q.h, Vec3::UnitZ()) * Eigen::AngleAxisd(q.v, Vec3::UnitX()) *
                           Eigen::AngleAxisd(-q.t, Vec3::UnitY())).toRotationMatrix();
    EXPECT_LT((compute_R_OE(Side::Right, q) - expected).cwiseAbs().maxCoeff(), kRotationTolerance);
  }
}

TEST_P(FramesBothEyes, FickRoundTrip) {
  std::mt19937 rng(2);
  for (int i = 0; i < 500; ++i) {
    const FickAngles q = test::random_pose(rng, 80);
    const FickAngles back = compute_fick_angles(GetParam(), compute_R_OE(GetParam(), q));
    EXPECT_NEAR(back.h, q.h, kAngleTolerance);
    EXPECT_NEAR(back.v, q.v, kAngleTolerance);
    EXPECT_NEAR(back.t, q.t, kAngleTolerance);
  }
}

// Anatomical angles mean the same for both eyes: the left eye's orientation is the mirror
// conjugate of the right's, and adduction turns each eye towards the nose.
TEST(Frames, LeftEyeIsMirrorConjugateOfRight) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const FickAngles q = test::random_pose(rng, 50);
    EXPECT_LT((compute_R_OE(Side::Left, q) - mirror(compute_R_OE(Side::Right, q))).cwiseAbs().maxCoeff(),
              kRotationTolerance);
  }
  const FickAngles adducted{deg(20), 0, 0};
  EXPECT_LT(compute_gaze_direction(compute_R_OE(Side::Right, adducted)).az, 0);  // right eye looks left
  EXPECT_GT(compute_gaze_direction(compute_R_OE(Side::Left, adducted)).az, 0);   // left eye looks right
  const FickAngles elevated{0, deg(20), 0};
  EXPECT_NEAR(compute_gaze_direction(compute_R_OE(Side::Right, elevated)).el, deg(20), kAngleTolerance);
  EXPECT_NEAR(compute_gaze_direction(compute_R_OE(Side::Left, elevated)).el, deg(20), kAngleTolerance);
}

// Intorsion turns the top of the globe (the 12 o'clock limbus) towards the nose in both eyes.
TEST_P(FramesBothEyes, IntorsionTurnsTwelveOClockNasally) {
  const Mat3 R = compute_R_OE(GetParam(), FickAngles{0, 0, deg(10)});
  const Vec3 top = R * Vec3::UnitZ();
  const double nasal_x = GetParam() == Side::Right ? -1.0 : 1.0;  // nose direction in O
  EXPECT_GT(top.x() * nasal_x, 0.1);
}

TEST_P(FramesBothEyes, GazeAnglesAndFickAgree) {
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    const FickAngles q = test::random_pose(rng, 50);
    const GazeDirection g = compute_gaze_direction(compute_R_OE(GetParam(), q));
    const GazeDirection expected = gaze_from_fick(GetParam(), q);
    EXPECT_NEAR(g.az, expected.az, kAngleTolerance);
    EXPECT_NEAR(g.el, expected.el, kAngleTolerance);
    const FickAngles back = fick_from_gaze(GetParam(), g, q.t);
    EXPECT_NEAR(back.h, q.h, kAngleTolerance);
    EXPECT_LT((compute_gaze_vector(g) - compute_line_of_sight(compute_R_OE(GetParam(), q))).norm(), 1e-12);
  }
}

// Listing's law defined by quaternions: no rotation component about the primary line of sight.
TEST_P(FramesBothEyes, ListingTorsionHasNoTorsionalQuaternionComponent) {
  for (double h = -40; h <= 40; h += 5) {
    for (double v = -40; v <= 40; v += 5) {
      const FickAngles q = compute_listing_pose(deg(h), deg(v));
      const Eigen::Quaterniond quat(compute_R_OE(GetParam(), q));
      EXPECT_NEAR(quat.y(), 0.0, 1e-14) << "h=" << h << " v=" << v;
    }
  }
}

TEST(Frames, ListingTorsionCheckValues) {
  EXPECT_NEAR(units::rad_to_deg(compute_listing_torsion(deg(30), deg(30))), 8.21, 0.005);   // intorsion
  EXPECT_NEAR(units::rad_to_deg(compute_listing_torsion(deg(-30), deg(30))), -8.21, 0.005); // extorsion
  EXPECT_EQ(compute_listing_torsion(deg(30), 0), 0.0);  // secondary positions: no false torsion
}

TEST_P(FramesBothEyes, OrientationJetMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const FickAngles q = test::random_pose(rng, 45);
    OrientationJet jet;
    compute_orientation_jet(GetParam(), q, true, jet);
    EXPECT_LT((jet.R - compute_R_OE(GetParam(), q)).cwiseAbs().maxCoeff(), kRotationTolerance);
    for (int k = 0; k < 3; ++k) {
      FickAngles qp = q, qm = q;
      double* p[3] = {&qp.h, &qp.v, &qp.t};
      double* m[3] = {&qm.h, &qm.v, &qm.t};
      *p[k] += kFdStep;
      *m[k] -= kFdStep;
      const Mat3 fd = (compute_R_OE(GetParam(), qp) - compute_R_OE(GetParam(), qm)) / (2 * kFdStep);
      EXPECT_LT((jet.dR[k] - fd).cwiseAbs().maxCoeff(), kFdTolerance);
      OrientationJet jp, jm;
      compute_orientation_jet(GetParam(), qp, false, jp);
      compute_orientation_jet(GetParam(), qm, false, jm);
      for (int j = 0; j < 3; ++j) {
        const Mat3 fd2 = (jp.dR[j] - jm.dR[j]) / (2 * kFdStep);
        EXPECT_LT((jet.d2R[j][k] - fd2).cwiseAbs().maxCoeff(), kFdTolerance);
      }
    }
  }
}

// dR/dq_k = [w_k ×] R: the angular-velocity Jacobian, including the pseudovector sign for the
// mirrored left eye.
TEST_P(FramesBothEyes, AngularVelocityJacobian) {
  std::mt19937 rng(6);
  for (int i = 0; i < 50; ++i) {
    const FickAngles q = test::random_pose(rng, 45);
    OrientationJet jet;
    compute_orientation_jet(GetParam(), q, false, jet);
    const Mat3 J = compute_angular_velocity_jacobian(GetParam(), q);
    for (int k = 0; k < 3; ++k) {
      Mat3 skew;
      const Vec3 w = J.col(k);
      skew << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
      EXPECT_LT((jet.dR[k] - skew * jet.R).cwiseAbs().maxCoeff(), kRotationTolerance);
    }
  }
}

TEST_P(FramesBothEyes, RotationAngleMatchesAngleAxis) {
  std::mt19937 rng(7);
  for (int i = 0; i < 100; ++i) {
    const Mat3 R = compute_R_OE(GetParam(), test::random_pose(rng, 60));
    EXPECT_NEAR(compute_rotation_angle(R), Eigen::AngleAxisd(R).angle(), 1e-12);
  }
  EXPECT_EQ(compute_rotation_angle(Mat3::Identity()), 0.0);
}

TEST(Frames, PrismDioptres) {
  EXPECT_NEAR(units::rad_to_pd(deg(34.16)), 67.9, 0.05);  // reference/clinical-conventions.md b3
  EXPECT_NEAR(units::pd_to_rad(units::rad_to_pd(0.3)), 0.3, 1e-15);
}

}  // namespace
}  // namespace eyesim
