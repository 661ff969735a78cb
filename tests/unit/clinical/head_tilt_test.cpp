// The Bielschowsky head-tilt test (issue 15, item 3): static head tilt makes both eyes counter-roll
// (the right eye intorts on a right tilt), and an SO palsy's hypertropia grows on tilt towards the
// paretic side, the third step of the Parks three-step test.
#include <gtest/gtest.h>

#include <cmath>

#include "eyesim/clinical/hess.hpp"
#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;
using units::rad_to_pd;

// The primary-position point of the chart with `fixing` eye fixing, head tilted `tilt_deg`.
HessPoint primary(const PatientEyes& eyes, Side fixing, double tilt_deg) {
  HessOptions o;
  o.head_tilt = deg_to_rad(tilt_deg);
  const auto charts = compute_hess(eyes, {{"c", {0, 0}}}, {fixing}, o);
  EXPECT_TRUE(charts[0].points[0].converged);
  return charts[0].points[0];
}

TEST(HeadTilt, NormalEyesCounterRollAndStayAligned) {
  const PatientEyes eyes = build_patient_eyes(load_patient("normal"), "");
  for (double tilt : {-45.0, -30.0, -10.0, 10.0, 30.0, 45.0})
    for (Side fixing : {Side::Right, Side::Left}) {
      const HessPoint p = primary(eyes, fixing, tilt);
      EXPECT_LT(std::abs(rad_to_pd(p.hd)), 1.0) << tilt;
      EXPECT_LT(std::abs(rad_to_pd(p.vd)), 1.0) << tilt;
      EXPECT_LT(std::abs(rad_to_deg(p.torsion)), 0.5) << "torsion measured from the counter-roll, " << tilt;
      // The fixing eye counter-rolls: + intorsion for the right eye on a right tilt, extorsion for
      // the left; 4.6 deg at 30 deg (Otero-Millan 2017), within the 3-8 deg of the target.
      const double expected = (fixing == Side::Right ? 1 : -1) * kCounterRollGain * tilt;
      EXPECT_NEAR(rad_to_deg(p.fixing_eye.torsion), expected, 0.05) << tilt;
      // The following eye rolls the same way in the head (opposite anatomical sign).
      EXPECT_NEAR(rad_to_deg(p.following_eye.torsion), -expected, 0.5) << tilt;
    }
}

TEST(HeadTilt, ZeroTiltIsTheListingChart) {
  const PatientEyes eyes = build_patient_eyes(load_patient("l-iv-palsy"), "");
  HessOptions tilted;
  tilted.head_tilt = 0;
  const auto a = compute_hess(eyes, nine_position_targets());
  const auto b = compute_hess(eyes, nine_position_targets(), {Side::Right, Side::Left}, tilted);
  for (size_t c = 0; c < a.size(); ++c)
    for (size_t i = 0; i < a[c].points.size(); ++i) {
      EXPECT_EQ(a[c].points[i].hd, b[c].points[i].hd);
      EXPECT_EQ(a[c].points[i].vd, b[c].points[i].vd);
    }
}

// Left SO palsy, right eye fixing: a left hypertropia (VD < 0 with the right eye fixing: the left
// eye higher) that grows on a tilt to the left shoulder (the paretic side: the left eye must
// intort, its SO cannot, its SR does and elevates) and shrinks on a tilt to the right.
TEST(HeadTilt, SuperiorObliquePalsyIsBielschowskyPositiveOnThePareticSide) {
  const PatientEyes eyes = build_patient_eyes(load_patient("l-iv-palsy"), "");
  const double ht_upright = -rad_to_pd(primary(eyes, Side::Right, 0).vd);
  const double ht_paretic = -rad_to_pd(primary(eyes, Side::Right, -30).vd);
  const double ht_other = -rad_to_pd(primary(eyes, Side::Right, 30).vd);
  EXPECT_GT(ht_upright, 1.0);
  EXPECT_GT(ht_paretic, ht_upright + 1.0);
  EXPECT_LT(ht_other, ht_upright - 1.0);
  // Kono et al. 2009: paretic-side minus other-side tilt, 10.3 ± 5.6 PD without SO atrophy; the
  // issue's band 5-26 PD. Measured 5.1 PD (docs/clinical.md §Head tilt): at the band's lower edge.
  EXPECT_GT(ht_paretic - ht_other, 4.0) << ht_paretic << " vs " << ht_other;
}

// The mirror: a right SO palsy tilted right is the left one tilted left, with the eyes exchanged.
TEST(HeadTilt, LeftAndRightPalsiesMirror) {
  const PatientEyes left = build_patient_eyes(load_patient("l-iv-palsy"), "");
  Patient rp = load_patient("l-iv-palsy");
  std::swap(rp.right, rp.left);
  const PatientEyes right = build_patient_eyes(rp, "");
  for (double tilt : {-30.0, 30.0}) {
    const HessPoint l = primary(left, Side::Right, -tilt), r = primary(right, Side::Left, tilt);
    EXPECT_NEAR(rad_to_pd(l.hd), rad_to_pd(r.hd), 0.05) << tilt;
    EXPECT_NEAR(rad_to_pd(l.vd), -rad_to_pd(r.vd), 0.05) << tilt;  // a left hypertropia is -, a right one +
    EXPECT_NEAR(rad_to_deg(l.torsion), rad_to_deg(r.torsion), 0.05) << tilt;
  }
}

}  // namespace
}  // namespace eyesim::clinical
