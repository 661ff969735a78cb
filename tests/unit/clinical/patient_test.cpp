// Patient files (clinical/src/patient.cpp) and their edits (clinical/src/patient_eyes.cpp):
// examples load, files round-trip exactly and are written atomically, every bad field is named
// by its JSON pointer, and no input crashes the loader.
#include "eyesim/clinical/patient.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "eyesim/clinical/patient_eyes.hpp"

namespace eyesim::clinical {
namespace {

using nlohmann::json;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Patient, EveryExampleLoadsBuildsAndRoundTrips) {
  const auto ids = builtin_patient_ids();
  ASSERT_GE(ids.size(), 12u);
  for (const auto& id : ids) {
    SCOPED_TRACE(id);
    const Patient p = load_patient(id);
    EXPECT_EQ(p.id, id);
    EXPECT_FALSE(p.notes.empty()) << "each example says what it demonstrates";
    const std::string text = patient_to_json(p);
    const Patient q = parse_patient_json(text);
    EXPECT_EQ(p, q);
    EXPECT_EQ(patient_to_json(q), text);  // canonical form is stable
    EXPECT_NO_THROW(build_patient_eyes(p, ""));
    for (const auto& [name, s] : p.scenarios) EXPECT_NO_THROW(build_patient_eyes(p, name));
  }
}

TEST(Patient, SaveIsAtomicAndRoundTrips) {
  const std::string dir = ::testing::TempDir() + "eyesim_save_" + std::to_string(getpid());
  ::mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/p.json";
  const Patient p = load_patient("r-esotropia-plan");
  save_patient_file(path, p);
  EXPECT_EQ(load_patient(path), p);
  // A failed save (target is a directory) throws, names the path and leaves no temporary file.
  const std::string blocked = dir + "/blocked";
  ::mkdir(blocked.c_str(), 0755);
  ::mkdir((blocked + "/x").c_str(), 0755);
  try {
    save_patient_file(blocked, p);
    FAIL();
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(blocked + ": ", 0), 0u) << e.what();
  }
  struct stat st;
  EXPECT_EQ(::stat((blocked + "/x").c_str(), &st), 0) << "the existing directory is untouched";
  EXPECT_NE(::stat((blocked + ".tmp." + std::to_string(getpid())).c_str(), &st), 0);
  EXPECT_THROW(save_patient_file(dir + "/no/such/dir/p.json", p), WriteError);
}

struct Bad {
  const char* name;
  const char* json_text;
  const char* where;
  const char* reason;
};
class BadPatient : public ::testing::TestWithParam<Bad> {};
INSTANTIATE_TEST_SUITE_P(
    Fields, BadPatient,
    ::testing::Values(
        Bad{"severity_range",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":1.5}]}}})",
            "/eyes/right/disorders/0/severity", "must be in [0, 1]"},
        Bad{"unknown_muscle",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"left":{"disorders":[{"type":"muscle_palsy","muscle":"XR","severity":0.5}]}}})",
            "/eyes/left/disorders/0/muscle", "unknown muscle"},
        Bad{"unknown_disorder",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":[{"type":"tired","severity":0.5}]}}})",
            "/eyes/right/disorders/0/type", "unknown disorder"},
        Bad{"recession_40mm",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"surgeries":[{"type":"recession","muscle":"MR","mm":40}]}}})",
            "/eyes/right/surgeries/0/mm", "beyond what is surgically possible"},
        Bad{"wrong_type", R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":{}}}})",
            "/eyes/right/disorders", "must be an array"},
        Bad{"division_for_vi",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":0.5,"division":"superior"}]}}})",
            "/eyes/right/disorders/0/division", "only a III nerve palsy"},
        Bad{"duane_type",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":[{"type":"duane","duane_type":4,"severity":0.5}]}}})",
            "/eyes/right/disorders/0/duane_type", "1, 2 or 3"},
        Bad{"schema", R"({"schema":"eyesim.patient/2","id":"x"})", "/schema", "eyesim.patient/1"},
        Bad{"id", R"({"schema":"eyesim.patient/1","id":"no spaces"})", "/id", "letters"},
        Bad{"unknown_top", R"({"schema":"eyesim.patient/1","id":"x","eyse":{}})", "/eyse", "unknown field"},
        Bad{"routing_shape",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"innervation_routing":[[1,0]]}}})",
            "/eyes/right/innervation_routing", "6×6"},
        Bad{"edit_range",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"muscles":{"LR":{"passive_stiffness_scale":50}}}}})",
            "/eyes/right/muscles/LR/passive_stiffness_scale", "must be in"},
        Bad{"measured_point",
            R"({"schema":"eyesim.patient/1","id":"x","measured":{"charts":[{"fixing":"right","points":[{"target":{"az":0,"el":0}}]}]}})",
            "/measured/charts/0/points/0", "following_eye"},
        Bad{"scenario_preop", R"({"schema":"eyesim.patient/1","id":"x","scenarios":{"pre-op":{}}})", "/scenarios/pre-op",
            "cannot be redefined"},
        Bad{"transposition_procedure",
            R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"surgeries":[{"type":"transposition","procedure":"magic"}]}}})",
            "/eyes/right/surgeries/0/procedure", "hummelsheim"},
        Bad{"not_json", "{\"schema\": ", "/", "not valid JSON"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_P(BadPatient, ErrorNamesTheJsonPointer) {
  try {
    parse_patient_json(GetParam().json_text);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), GetParam().where) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().reason), std::string::npos) << e.what();
  }
}

// An advancement that would put the MR insertion on the cornea is refused when the eyes are
// built, naming the surgery.
TEST(Patient, TranspositionOntoTheCorneaIsRefused) {
  const Patient p = parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"surgeries":[{"type":"advancement","muscle":"MR","mm":6}]}}})");
  try {
    build_patient_eyes(p, "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/eyes/right/surgeries/0");
    EXPECT_NE(std::string(e.what()).find("cornea"), std::string::npos);
  }
}

TEST(Patient, WarningsForUnusualButPossibleValues) {
  std::vector<std::string> warnings;
  parse_patient_json(
      R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"surgeries":[{"type":"recession","muscle":"MR","mm":7}]}}})",
      &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("Harcourt"), std::string::npos);
}

// Mutated example files never crash the loader: they parse, or throw InputError.
TEST(Patient, MutatedFilesNeverCrash) {
  const std::string seed = read_file(EYESIM_SOURCE_DIR "/patients/r-esotropia-plan.json");
  std::mt19937 rng(7);
  const std::string alphabet = "{}[]\",:0123456789.-eE abcxyz\\\n";
  int parsed = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = seed;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const size_t pos = rng() % t.size();
      switch (rng() % 3) {
        case 0: t[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: t.erase(pos, 1 + rng() % 8); break;
        default: t.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    try {
      const Patient p = parse_patient_json(t);
      ++parsed;
      EXPECT_EQ(parse_patient_json(patient_to_json(p)), p);
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(parsed, 10);
}

// Disorders are parameter edits: each maps to its documented change and nothing else.
TEST(PatientEyes, DisordersAreParameterEdits) {
  const Patient p = parse_patient_json(R"({"schema":"eyesim.patient/1","id":"x","eyes":{"right":{"disorders":[
      {"type":"nerve_palsy","nerve":"VI","severity":0.5},{"type":"restriction","muscle":"IR","severity":0.5},
      {"type":"duane","duane_type":3,"severity":0.4},{"type":"ino","severity":0.6}]}}})");
  const PatientEyes eyes = build_patient_eyes(p, "");
  const PatientEye& r = eyes.right;
  EXPECT_DOUBLE_EQ(r.innervation.gain[Muscle::LR], 0.5);
  EXPECT_DOUBLE_EQ(r.model.muscles[Muscle::LR].activation_cap, 0.5);
  EXPECT_DOUBLE_EQ(r.model.muscles[Muscle::IR].passive_force_scale, 3.0);
  EXPECT_DOUBLE_EQ(r.innervation.routing(0, 0), 0.6);  // LR <- its own (VI) command
  EXPECT_DOUBLE_EQ(r.innervation.routing(0, 1), 0.4);  // LR <- the MR command
  EXPECT_DOUBLE_EQ(r.innervation.phasic_gain[Muscle::MR], 0.4);
  // The reference eye and the other eye are untouched.
  EXPECT_DOUBLE_EQ(r.reference.muscles[Muscle::IR].passive_force_scale, 1.0);
  EXPECT_DOUBLE_EQ(eyes.left.innervation.gain[Muscle::LR], 1.0);
  EXPECT_EQ(eyes.left.innervation.routing, (Eigen::Matrix<double, 6, 6>::Identity()));
}

// A recession moves the insertion back along the arc of contact by its amount (arc length at
// the insertion radius) and keeps it on the globe; a resection shortens the tendon by the amount
// plus the surgical loss.
TEST(PatientEyes, SurgeryGeometry) {
  const PatientEyes healthy = build_patient_eyes(load_patient("normal"), "");
  const EyeModel& eye = healthy.right.model;
  const EyeModel rec = apply_surgery(eye, Surgery{SurgeryType::Recession, Muscle::MR, 5, {}}, "test");
  const Vec3 a = eye.muscles[Muscle::MR].p_EIns, b = rec.muscles[Muscle::MR].p_EIns;
  EXPECT_NEAR(b.norm(), a.norm(), 1e-15);
  EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())) * a.norm(), 0.005, 1e-12);
  EXPECT_LT(b.y(), a.y());  // further from the limbus (posterior)
  const EyeModel res = apply_surgery(eye, Surgery{SurgeryType::Resection, Muscle::LR, 3, {}}, "test");
  EXPECT_NEAR(eye.muscles[Muscle::LR].tendon_slack_length - res.muscles[Muscle::LR].tendon_slack_length,
              0.003 + kResectionSurgicalLossMm * 1e-3, 1e-15);
  const EyeModel zero = apply_surgery(eye, Surgery{SurgeryType::Resection, Muscle::LR, 0, {}}, "test");
  EXPECT_EQ(zero.muscles[Muscle::LR].tendon_slack_length, eye.muscles[Muscle::LR].tendon_slack_length);
  // Left eye: the same surgery is its mirror image.
  const EyeModel recl = apply_surgery(healthy.left.model, Surgery{SurgeryType::Recession, Muscle::MR, 5, {}}, "test");
  EXPECT_LT((recl.muscles[Muscle::MR].p_EIns - mirror_to_left(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace eyesim::clinical
