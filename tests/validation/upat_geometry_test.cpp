// Cross-check of the path model on a second, independently published geometry: the open UPAT
// OpenSim eye model (Filip, Stanev, Moustakas 2018; reference/upat/). Its primary-position path
// lengths, fibre lengths and moment arms were derived from the .osim coordinates in
// reference/model-physics.md §1.6 with the same planar-geodesic formulas — an independent
// implementation of the wrap we must agree with to the printed precision.
#include <gtest/gtest.h>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/osim_import.hpp"

namespace eyesim {
namespace {

// UPAT v4 coordinates (metres, X anterior, Y superior, Z right) mapped to the eyesim right-eye
// frame (x temporal = UPAT Z, y anterior = UPAT X, z superior = UPAT Y), in mm; muscle numbers
// from reference/model-physics.md §1.3. Small inline model, as STYLE.md §6 suggests.
constexpr const char* kUpatModel = R"({
  "schema": "eyesim.model/1", "name": "upat-test", "interpupillary_distance_mm": 62,
  "globe": {"radius_mm": 12, "mass_g": 7.5},
  "orbital_tissue": {"k_p_g_per_deg": 0.33, "k_c_g_per_deg3": 1.56, "cubic_scale": 1e-4, "viscosity_Nms_per_rad": 0.002},
  "activation_dynamics": {"activation_time_constant_ms": 5, "deactivation_time_constant_ms": 5},
  "max_shortening_speed_at_globe_deg_s": 900,
  "curves": {"active_force_length": {"min_norm_active_fiber_length": 0.55, "transition_norm_fiber_length": 0.7,
             "max_norm_active_fiber_length": 1.8, "shallow_ascending_slope": 2.4, "minimum_value": 0},
             "passive_force_length": {"strain_at_zero_force": -0.18, "strain_at_one_norm_force": 0.4}},
  "muscles": {
    "LR": {"origin_mm": [-13, -34, 0.6], "pulley_mm": [12, -10.2, 0.3], "insertion_mm": [10.1, 6.5, 0],
           "optimal_fiber_length_mm": 48.98, "tendon_slack_length_mm": 8.4, "max_isometric_force_g": 150.0},
    "MR": {"origin_mm": [-17, -30, 0.6], "pulley_mm": [-14.6, -5.3, 0.14], "insertion_mm": [-9.6, 8.8, 0],
           "optimal_fiber_length_mm": 40.84, "tendon_slack_length_mm": 3.8, "max_isometric_force_g": 160.5},
    "SR": {"origin_mm": [-16, -31.7, 3.6], "pulley_mm": [-2, -9.2, 12], "insertion_mm": [0, 7.6, 10.4],
           "optimal_fiber_length_mm": 44.87, "tendon_slack_length_mm": 5.4, "max_isometric_force_g": 120.0},
    "IR": {"origin_mm": [-16, -31.7, -2.4], "pulley_mm": [-4.2, -4.2, -12.8], "insertion_mm": [0, 8.05, -10.2],
           "optimal_fiber_length_mm": 45.49, "tendon_slack_length_mm": 4.8, "max_isometric_force_g": 145.5},
    "SO": {"origin_mm": [-16.4402, -30.8342, 1.14521], "pulley_mm": [-15.2, 8.2, 12.2], "insertion_mm": [2.9, -4.4, 11],
           "optimal_fiber_length_mm": 39.56, "tendon_slack_length_mm": 26.5, "max_isometric_force_g": 61.5},
    "IO": {"origin_mm": [-11.1, 11.3, -15.4], "pulley_mm": [0, -7.18, -13.5], "insertion_mm": [9, -8, 0],
           "optimal_fiber_length_mm": 41.10, "tendon_slack_length_mm": 1.5, "max_isometric_force_g": 57.0}}})";

struct Expected {
  Muscle muscle;
  double length_mm, pulley_insertion_mm, l_norm;
  Vec3 moment_arm_mm;  // in eyesim components (x: +elevation, y: +extorsion, z: +adduction)
};

// §1.6 prints lengths and moment arms to 0.01 mm and l/l_opt to 0.001.
constexpr double kLengthTolerance = 0.006;  // mm
constexpr double kNormTolerance = 0.0006;
constexpr double kArmTolerance = 0.006;     // mm

const std::vector<Expected> kExpected = {
    {Muscle::LR, 51.58, 17.06, 0.882, {0.13, -0.20, -12.00}}, {Muscle::MR, 39.78, 14.96, 0.881, {0.08, 0.09, 12.00}},
    {Muscle::SR, 44.90, 17.10, 0.880, {11.89, -1.32, 0.97}},  {Muscle::IR, 44.90, 13.22, 0.881, {-11.24, 3.30, 2.60}},
    {Muscle::SO, 62.73, 22.14, 0.916, {-6.85, -9.64, -2.05}}, {Muscle::IO, 38.14, 16.50, 0.892, {7.41, 8.33, -4.43}}};

void expect_upat_primary_geometry(const EyeModel& eye) {
  PerMuscle<MusclePath> paths;
  compute_muscle_paths(eye, FickAngles{}, false, paths);
  for (const Expected& e : kExpected) {
    const MuscleParameters& m = eye.muscle(e.muscle);
    const MusclePath& p = paths[e.muscle];
    SCOPED_TRACE(std::string(muscle_name(e.muscle)));
    EXPECT_TRUE(p.wraps);
    EXPECT_NEAR(p.length * 1e3, e.length_mm, kLengthTolerance);
    EXPECT_NEAR((p.length - (m.p_OPul - m.p_OOri).norm()) * 1e3, e.pulley_insertion_mm, kLengthTolerance);
    EXPECT_NEAR(compute_muscle_tension(m, p.length, 0).norm_fiber_length, e.l_norm, kNormTolerance);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.moment_arm_O[k] * 1e3, e.moment_arm_mm[k], kArmTolerance) << k;
  }
}

TEST(UpatGeometry, PrimaryPositionPathsMatchTheIndependentDerivation) {
  expect_upat_primary_geometry(parse_model_json(kUpatModel, "upat-test").right);
}

// The same numbers from the .osim file itself, through the importer's frame mapping (no hand
// typing): path lengths, wrapped segments, fibre lengths on UPAT's curves and moment arms.
TEST(UpatGeometry, ImportedV4ModelReproducesTheDerivation) {
  const OculomotorModel model =
      load_osim_model(std::string(EYESIM_SOURCE_DIR) + "/data/upat/UPAT_Eye_Model_Passive_Pulleys_v4.osim");
  SCOPED_TRACE("right eye of the imported v4 model");
  expect_upat_primary_geometry(model.right);
}

}  // namespace
}  // namespace eyesim
