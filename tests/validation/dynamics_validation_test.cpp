// Dynamics against physiology (issue #4): the seed's firing-rate saccades keep the vertical and
// torsional components still; near fixation converges each eye by atan(IPD/2 / d); the plant's
// dominant time constant is Robinson's 0.2 s (the calibration of the tissue viscosity; also the
// calibration row plant.time_constant of `eyesim validate`).
#include <gtest/gtest.h>

#include <cmath>

#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/frames.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/engine/validation.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

const OculomotorModel& model() { return test::default_model(); }

// The seed drove 13° and 22° temporal saccades of the right LR from firing rates (eq. 7), other
// muscles at 0.05, and checked that the vertical and torsional rotations stay put while the
// horizontal one follows the command. Torsion is measured as oculomotor research measures it: from
// Listing's plane (Fick torsion minus the Listing torsion of the same h, v). Fick torsion itself
// must change along a horizontal movement at an elevation other than 0 — here the protocol's rest
// pose, −1.4° — and the plain Fick check counted that geometric ("false") torsion as a path error
// (the 22° run: 0.52° of Fick torsion, 0.32° from Listing's plane).
TEST(DynamicsValidation, FiringRateSaccadesAreHorizontal) {
  for (const char* file : {"lr-13deg.csv", "lr-22deg.csv"}) {
    const FiringRateProfile p = load_firing_rate_csv(std::string(EYESIM_SOURCE_DIR "/data/firing-rates/") + file);
    SimulationOptions o;
    o.simulate_left = false;
    const auto traj = simulate(model().right, model().left, make_firing_rate_input(p), p.time.back(), 1000, o);
    const FickAngles start = traj.front().right.pose, end = traj.back().right.pose;
    EXPECT_LT(end.h, start.h - deg_to_rad(5)) << file;  // abducts (temporal)
    auto from_listing = [](const FickAngles& q) { return q.t - compute_listing_torsion(q.h, q.v); };
    for (const auto& s : traj) {
      EXPECT_LT(std::abs(rad_to_deg(s.right.pose.v - start.v)), 0.5) << file << " t=" << s.time;
      EXPECT_LT(std::abs(rad_to_deg(from_listing(s.right.pose) - from_listing(start))), 0.5) << file << " t=" << s.time;
    }
    std::printf("%s: h %.2f -> %.2f deg (v %.2f, t %.2f)\n", file, rad_to_deg(start.h), rad_to_deg(end.h),
                rad_to_deg(end.v), rad_to_deg(end.t));
  }
}

// Vergence: fixating a near target straight ahead, each eye adducts by atan(IPD/2 / d).
TEST(DynamicsValidation, NearFixationConverges) {
  const InnervationOptions law = clinic_innervation_law();
  const double d = 0.3;
  const ExcitationFunction u =
      make_gaze_sequence(model().right, model().left, {{0, {0, 0}, false, d}}, law, 0.005, model().interpupillary_distance);
  const auto traj = simulate(model().right, model().left, u, 0.05, 100);
  const double expected = rad_to_deg(std::atan(0.5 * model().interpupillary_distance / d));
  EXPECT_NEAR(rad_to_deg(traj.back().right.pose.h), expected, 0.05);
  EXPECT_NEAR(rad_to_deg(traj.back().left.pose.h), expected, 0.05);
}

// The whole plant's dominant time constant — 63 % of the return after a step of innervation from
// 20° to primary — is 0.2 s (Robinson 1964), the value the tissue viscosity was chosen for.
TEST(DynamicsValidation, PlantTimeConstant) {
  EXPECT_NEAR(compute_plant_time_constant(model()), 0.2, 0.02);
}

// The paper says its model turns the eye at up to 900–1000 °/s; the issue asks that no input exceed
// ~1000 °/s. The hardest inputs: a full-range bang from one rectus to its antagonist (horizontal and vertical), the
// other muscles at 0.05, starting settled at the first extreme.
TEST(DynamicsValidation, NoInputExceedsTheSeedsSpeedLimit) {
  struct Bang {
    Muscle from, to;
  };
  for (const Bang b : {Bang{Muscle::MR, Muscle::LR}, Bang{Muscle::LR, Muscle::MR}, Bang{Muscle::IR, Muscle::SR},
                       Bang{Muscle::SR, Muscle::IR}}) {
    // From the fixation extreme (the first muscle at 1, settled) to the second muscle at its burst
    // ceiling (max_dynamic_activation: the tetanic reserve), the hardest drive there is.
    const double full = max_dynamic_activation(model().right.muscles[b.to]);
    const ExcitationFunction u = [b, full](double t, MuscleActivations& r, MuscleActivations& l) {
      for (Muscle m : kAllMuscles) r[m] = l[m] = 0.05;
      r[t < 0.01 ? b.from : b.to] = l[t < 0.01 ? b.from : b.to] = t < 0.01 ? 1.0 : full;
    };
    SimulationOptions o;
    o.simulate_left = false;
    const auto traj = simulate(model().right, model().left, u, 0.2, 5000, o);
    double peak = 0;
    for (const auto& s : traj) peak = std::max(peak, rad_to_deg(s.right.w_OE_O.norm()));
    EXPECT_LT(peak, 1000) << muscle_name(b.from) << " -> " << muscle_name(b.to);
    std::printf("bang %s -> %s: %.0f deg/s\n", std::string(muscle_name(b.from)).c_str(), std::string(muscle_name(b.to)).c_str(), peak);
    EXPECT_GT(peak, 200) << "the bang must move the eye fast (" << muscle_name(b.to) << ")";
  }
}

}  // namespace
}  // namespace eyesim
