// Model files (engine/src/model/model_io.cpp): the built-in model, unit conversion, the mirrored left
// eye, and an error naming the JSON path for every kind of bad field.
#include "eyesim/engine/model_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "eyesim/engine/load_model.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using nlohmann::json;

json builtin_json() {
  // The built-in text, re-read from the source tree copy through the public loader's own path:
  // round-trip via a file so load_model_file is exercised too.
  static const json j = [] {
    std::ifstream in(EYESIM_SOURCE_DIR "/engine/models/openeyesim-2016.json");
    return json::parse(in);
  }();
  return j;
}

TEST(ModelIo, BuiltInModelHasTheSeedTables) {
  const OculomotorModel& m = test::default_model();
  EXPECT_EQ(m.name, "openeyesim-2016");
  EXPECT_DOUBLE_EQ(m.interpupillary_distance, 0.062);
  EXPECT_DOUBLE_EQ(m.right.globe_radius, 0.012);
  EXPECT_DOUBLE_EQ(m.right.globe_mass, 0.0075);
  const MuscleParameters& mr = m.right.muscle(Muscle::MR);
  EXPECT_NEAR(mr.max_isometric_force, 74.8 * 9.80665e-3, 1e-15);
  EXPECT_NEAR(mr.optimal_fiber_length, 0.0319, 1e-15);
  EXPECT_NEAR(mr.tendon_slack_length, 0.00491, 1e-15);
  EXPECT_LT((mr.p_EIns - Vec3(-0.0097, 0.00884, 0)).norm(), 1e-15);
  // MR insertion x < 0 is nasal for the right eye: Table 1's x axis is temporal.
  EXPECT_LT(mr.p_EIns.x(), 0);
  EXPECT_GT(m.right.muscle(Muscle::LR).p_EIns.x(), 0);
  EXPECT_EQ(m.right.activation_time_constant, 0.005);
  EXPECT_NEAR(m.right.tissue.k_linear, 0.32 * 9.80665e-3 * 180 / units::kPi * 0.012, 1e-15);
  // The LR insertion (11.994 mm) was projected onto the 12 mm globe, and said so.
  EXPECT_NEAR(m.right.muscle(Muscle::LR).p_EIns.norm(), 0.012, 1e-15);
  bool noted = false;
  for (const auto& n : m.notes) noted |= n.find("LR insertion") != std::string::npos;
  EXPECT_TRUE(noted);
}

// v_max: the default model gives it in l_opt/s (10, OpenSim's default); the seed's rule from a
// rotation speed at the globe (v_max·l_opt = ω·R) is still read, and a muscle may give its own.
TEST(ModelIo, MaxContractionVelocityInLoptPerSecondOrFromGlobeSpeed) {
  for (Muscle mu : kAllMuscles) EXPECT_EQ(test::default_model().right.muscle(mu).max_contraction_velocity, 10.0);
  json j = builtin_json();
  j.erase("max_contraction_velocity_lopt_per_s");
  j["max_shortening_speed_at_globe_deg_s"] = 900;
  j["muscles"]["SO"]["max_contraction_velocity_lopt_per_s"] = 7.5;
  const OculomotorModel m = parse_model_json(j.dump(), "test");
  for (Muscle mu : kAllMuscles) {
    const MuscleParameters& p = m.right.muscle(mu);
    if (mu == Muscle::SO) {
      EXPECT_EQ(p.max_contraction_velocity, 7.5);
      continue;
    }
    EXPECT_NEAR(p.max_contraction_velocity * p.optimal_fiber_length / m.right.globe_radius, units::deg_to_rad(900), 1e-12);
  }
}

// The burst force reserve reaches every muscle of both eyes; without it a model has none (1).
TEST(ModelIo, BurstForceReserve) {
  for (Muscle mu : kAllMuscles) {
    EXPECT_EQ(test::default_model().right.muscle(mu).burst_reserve, 2.145);
    EXPECT_EQ(test::default_model().left.muscle(mu).burst_reserve, 2.145);
    EXPECT_EQ(max_dynamic_activation(test::default_model().left.muscle(mu)), 2.145);
  }
  json j = builtin_json();
  j.erase("burst_force_reserve");
  const OculomotorModel m = parse_model_json(j.dump(), "test");
  for (Muscle mu : kAllMuscles) EXPECT_EQ(max_dynamic_activation(m.right.muscle(mu)), 1.0);
}

// curves.primary_norm_fiber_length (1.0 in the default model) places each muscle's curves so
// that its primary fibre length reads that value, on both eyes (docs/model.md §Operating point).
TEST(ModelIo, CurvesArePlacedAtThePrimaryOperatingPoint) {
  for (Side side : {Side::Right, Side::Left}) {
    const EyeModel& eye = test::default_model().eye(side);
    PerMuscle<MusclePath> paths;
    compute_muscle_paths(eye, FickAngles{}, false, paths);
    for (Muscle mu : kAllMuscles) {
      const MuscleParameters& m = eye.muscle(mu);
      EXPECT_NEAR(compute_muscle_tension(m, paths[mu].length, 0).norm_fiber_length, 1.0, 1e-12);
      EXPECT_GT(m.curve_length_offset, 0.05);  // the paper's l_ts/l_opt alone give 1.09–1.15
    }
  }
}

TEST(ModelIo, LeftEyeIsTheMirrorOfTheRight) {
  const OculomotorModel& m = test::default_model();
  EXPECT_EQ(m.left.side, Side::Left);
  for (Muscle mu : kAllMuscles) {
    const MuscleParameters &r = m.right.muscle(mu), &l = m.left.muscle(mu);
    EXPECT_EQ(l.p_OOri, mirror_to_left(r.p_OOri));
    EXPECT_EQ(l.p_OPul, mirror_to_left(r.p_OPul));
    EXPECT_EQ(l.p_EIns, mirror_to_left(r.p_EIns));
    EXPECT_EQ(l.max_isometric_force, r.max_isometric_force);
  }
  EXPECT_GT(m.left.muscle(Muscle::MR).p_EIns.x(), 0);  // nasal is +x (patient's right) for the left eye
  EXPECT_EQ(m.p_HEye(Side::Right).x(), 0.031);
  EXPECT_EQ(m.p_HEye(Side::Left).x(), -0.031);
}

TEST(ModelIo, FileRoundTripMatchesBuiltIn) {
  const OculomotorModel file = load_model_file(EYESIM_SOURCE_DIR "/engine/models/openeyesim-2016.json");
  const OculomotorModel& builtin = test::default_model();
  for (Muscle mu : kAllMuscles) {
    EXPECT_EQ(file.right.muscle(mu).p_EIns, builtin.right.muscle(mu).p_EIns);
    EXPECT_EQ(file.right.muscle(mu).max_contraction_velocity, builtin.right.muscle(mu).max_contraction_velocity);
  }
  EXPECT_NE(file.source, builtin.source);
}

// Each bad field names its JSON path.
struct BadField {
  const char* name;
  std::function<void(json&)> edit;
  const char* where;
  const char* reason_contains;
};

class BadModel : public ::testing::TestWithParam<BadField> {};
INSTANTIATE_TEST_SUITE_P(
    Fields, BadModel,
    ::testing::Values(
        BadField{"negative_fibre_length", [](json& j) { j["muscles"]["SO"]["optimal_fiber_length_mm"] = -1; },
                 "muscles.SO.optimal_fiber_length_mm", "must be > 0"},
        BadField{"zero_force", [](json& j) { j["muscles"]["LR"]["max_isometric_force_g"] = 0; },
                 "muscles.LR.max_isometric_force_g", "must be > 0"},
        BadField{"missing_field", [](json& j) { j["muscles"]["IR"].erase("insertion_mm"); },
                 "muscles.IR.insertion_mm", "is missing"},
        BadField{"missing_muscle", [](json& j) { j["muscles"].erase("IO"); }, "muscles.IO", "is missing"},
        BadField{"unknown_muscle", [](json& j) { j["muscles"]["XR"] = j["muscles"]["LR"]; }, "muscles.XR",
                 "unknown field"},
        BadField{"typo", [](json& j) { j["muscles"]["MR"]["optimal_fibre_length_mm"] = 30; },
                 "muscles.MR.optimal_fibre_length_mm", "unknown field"},
        BadField{"wrong_type", [](json& j) { j["globe"]["radius_mm"] = "12"; }, "globe.radius_mm", "must be a number"},
        BadField{"short_vector", [](json& j) { j["muscles"]["SR"]["origin_mm"] = {1, 2}; }, "muscles.SR.origin_mm",
                 "array of 3"},
        BadField{"vector_entry", [](json& j) { j["muscles"]["SR"]["pulley_mm"][1] = nullptr; },
                 "muscles.SR.pulley_mm[1]", "must be a number"},
        BadField{"ipd_range", [](json& j) { j["interpupillary_distance_mm"] = 500; }, "interpupillary_distance_mm",
                 "must be in"},
        BadField{"schema", [](json& j) { j["schema"] = "eyesim.model/9"; }, "schema", "eyesim.model/1"},
        BadField{"insertion_inside", [](json& j) { j["muscles"]["MR"]["insertion_mm"] = {-5, 5, 0}; },
                 "muscles.MR.insertion_mm", "inside the globe"},
        BadField{"pulley_inside", [](json& j) { j["muscles"]["LR"]["pulley_mm"] = {8, 0, 0}; }, "muscles.LR.pulley_mm",
                 "inside the globe"},
        BadField{"segment_through_globe", [](json& j) { j["muscles"]["LR"]["pulley_mm"] = {13, 20, 0}; },
                 "muscles.LR.pulley_mm", "passes through the globe"},
        BadField{"curve_constraint",
                 [](json& j) { j["curves"]["active_force_length"]["transition_norm_fiber_length"] = 1.2; }, "curves",
                 "transition_norm_fiber_length"},
        BadField{"tau", [](json& j) { j["activation_dynamics"]["activation_time_constant_ms"] = 0; },
                 "activation_dynamics.activation_time_constant_ms", "must be > 0"},
        BadField{"fiber_damping", [](json& j) { j["curves"]["fiber_damping"] = 0; }, "curves.fiber_damping",
                 "must be > 0"},
        BadField{"burst_reserve_below_one", [](json& j) { j["burst_force_reserve"] = 0.5; }, "burst_force_reserve",
                 "must be in"},
        BadField{"two_vmax_rules", [](json& j) { j["max_shortening_speed_at_globe_deg_s"] = 1000; },
                 "max_shortening_speed_at_globe_deg_s", "not both"},
        BadField{"no_vmax", [](json& j) { j.erase("max_contraction_velocity_lopt_per_s"); },
                 "max_contraction_velocity_lopt_per_s", "required"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_P(BadModel, ErrorNamesTheJsonPath) {
  json j = builtin_json();
  GetParam().edit(j);
  try {
    parse_model_json(j.dump(), "test");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), GetParam().where) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().reason_contains), std::string::npos) << e.what();
  }
}

TEST(ModelIo, GarbageNeverCrashes) {
  for (const char* text : {"", "{", "[]", "null", "42", "{\"schema\": 1}", "{\"schema\": \"eyesim.model/1\"}",
                           "\xff\xfe", "{\"schema\": \"eyesim.model/1\", \"name\": \"x\", \"muscles\": []}"}) {
    EXPECT_THROW(parse_model_json(text, "garbage"), InputError) << text;
  }
  EXPECT_THROW(load_model_file("/nonexistent/model.json"), InputError);
  try {
    load_model("no-such-model");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--model");
    EXPECT_NE(std::string(e.what()).find("openeyesim-2016"), std::string::npos);  // lists known names
  }
}

}  // namespace
}  // namespace eyesim
