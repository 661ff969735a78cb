// The validation of the two model options of issue 15 (docs/validation.md §Both options combined):
// each LIMIT row that an option brings into tolerance is a check here, of that option, not of the
// default model. An option's model is the built-in file with the option set (as a user would
// write it); every engine row and every clinical row (its patients put on that model,
// run_clinical_validation(model)) is computed, and the rows that leave their bands are pinned too,
// so that docs/validation.md's account of what each option fixes and breaks stays true.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "eyesim/clinical/validation.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/validation.hpp"

namespace eyesim {
namespace {

nlohmann::json builtin_model_json() {
  std::ifstream in(EYESIM_SOURCE_DIR "/engine/models/openeyesim-2016.json");
  EXPECT_TRUE(in);
  return nlohmann::json::parse(in);
}

// Issue 15's length–tension–innervation law at the sensitivity-grid setting "D2" (docs/validation.md
// §Muscle law): developed tension straight in length, slope 2 per l_opt; the Millard passive curve kept.
nlohmann::json lti_d2() {
  return {{"law", "lti"}, {"developed_tension_slope", 2},
          {"provenance", "issue 15 sensitivity-grid setting D2 (docs/validation.md, Muscle law); not sourced constants"}};
}

// Every engine and clinical row of the model `j`, by id.
std::map<std::string, ValidationRow> rows_of(const nlohmann::json& j, const std::string& tag) {
  const std::string path = ::testing::TempDir() + "option_" + tag + "_" + std::to_string(getpid()) + ".json";
  {
    std::ofstream out(path);
    out << j.dump();
  }
  std::map<std::string, ValidationRow> rows;
  for (ValidationRow& r : run_engine_validation(parse_model_json(j.dump(), path))) rows[r.id] = r;
  for (ValidationRow& r : clinical::run_clinical_validation(path)) rows[r.id] = r;
  std::remove(path.c_str());
  return rows;
}

std::set<std::string> failing(const std::map<std::string, ValidationRow>& rows) {
  std::set<std::string> out;
  for (const auto& [id, r] : rows)
    if (!r.pass && !r.limitation && !r.informational) out.insert(id);
  return out;
}

void expect_pass(const std::map<std::string, ValidationRow>& rows, const std::set<std::string>& ids) {
  for (const std::string& id : ids) {
    SCOPED_TRACE(id);
    ASSERT_TRUE(rows.count(id));
    EXPECT_TRUE(rows.at(id).pass) << rows.at(id).ours << " " << rows.at(id).miss;
  }
}

// The lti law alone (fixed pulleys, the built-in tissue viscosity): the SO palsy's V pattern, the
// comitant MR recession dose and the 5 deg saccade's peak come into their bands; Listing targets
// go out of reach and the plant time constant (a calibration row) falls to 0.164 s. The complete VI
// palsy's largest hypertropia (11.6 PD, at an oblique corner of the chart) failed the 0-8 PD band
// until session 8; that band is Pihlblad's figure for central and lateral gaze, and over the whole
// chart her Hess-screen figure (range 2-24 PD) applies (docs/validation.md §Clinical fidelity).
TEST(OptionValidation, LtiLawAtD2) {
  nlohmann::json j = builtin_model_json();
  j["muscle_law"] = lti_d2();
  const auto rows = rows_of(j, "lti_d2");
  expect_pass(rows, {"hess.so.v_pattern", "dose.comitant.mr_recession", "saccade.peak_velocity.5"});
  EXPECT_EQ(failing(rows), (std::set<std::string>{"innervation.listing_unreachable", "plant.time_constant"}));
}

// Both options: coordinated pulleys and the lti law at D2, with the tissue viscosity re-bisected
// to the calibration (plant time constant 0.2 s: 1.0e-3 N·m·s/rad, docs/model.md §Tissue
// viscosity). Three LIMIT rows come into tolerance; one passing row, the Jensen's ET change, leaves
// its band (61.4 PD > 58).
TEST(OptionValidation, CoordinatedPulleysWithLtiLawAtD2) {
  nlohmann::json j = builtin_model_json();
  j["pulleys"] = "coordinated";
  j["muscle_law"] = lti_d2();
  j["orbital_tissue"]["viscosity_Nms_per_rad"] = 1.0e-3;
  const auto rows = rows_of(j, "coordinated_lti_d2");
  expect_pass(rows, {"hess.so.v_pattern", "dose.comitant.mr_recession", "saccade.peak_velocity.5",
                     "plant.time_constant", "saccade.peak_velocity.15", "hess.complete_vi.hypertropia"});
  EXPECT_EQ(failing(rows), (std::set<std::string>{"surgery.chronic_vi.jensen.change"}));
}

// A Hess point whose statics do not converge must not read as orthophoria. With coordinated
// pulleys and the lti law's exponential passive curve (D2-E), the chronic VI palsy after MR
// recession + Hummelsheim stretches the transposed SR and IR to l~ 1.16 and the moving-pulley
// statics stop at line_search_failed; both Hummelsheim rows are then NaN and FAIL (before, the
// flagged point's zeros gave post-op 0 PD, a pass). Since session 8 the chronic MR contracts to
// the adaptation's fixed point and D2-E's rate 11.5 converges there; rate 13 (a steeper passive
// curve) does not, and serves the same check.
TEST(OptionValidation, ANonConvergedPointFailsItsRow) {
  nlohmann::json j = builtin_model_json();
  j["pulleys"] = "coordinated";
  j["muscle_law"] = lti_d2();
  j["muscle_law"]["passive_force_at_primary"] = 0.053;
  j["muscle_law"]["passive_exponential_rate"] = 13;
  const auto rows = rows_of(j, "coordinated_lti_d2e");
  for (const char* id : {"surgery.chronic_vi.hummelsheim.change", "surgery.chronic_vi.hummelsheim.post_op"}) {
    SCOPED_TRACE(id);
    ASSERT_TRUE(rows.count(id));
    EXPECT_TRUE(std::isnan(rows.at(id).ours));
    EXPECT_FALSE(rows.at(id).pass);
    EXPECT_FALSE(rows.at(id).limitation);
  }
}

}  // namespace
}  // namespace eyesim
