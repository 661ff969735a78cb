// The whole table of `eyesim validate` for the built-in model (engine, clinical and OpenSim rows):
// its exact row ids, its exact LIMIT ids and calibration ids, and the reviewed table of known
// limitations as docs/validation.md prints it. A row that joins or leaves, or a limitation that
// comes back into tolerance (a stale table entry), fails here until the table and the docs say so.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "eyesim/clinical/validation.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/opensim_replay.hpp"
#include "eyesim/engine/validation.hpp"

namespace eyesim {
namespace {

class ValidationTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rows_ = new std::vector<ValidationRow>(run_engine_validation(load_builtin_model(default_model_name())));
    const std::vector<ValidationRow> clinical = clinical::run_clinical_validation();
    const std::vector<ValidationRow> opensim = run_opensim_crosscheck();
    rows_->insert(rows_->end(), clinical.begin(), clinical.end());
    rows_->insert(rows_->end(), opensim.begin(), opensim.end());
  }
  static void TearDownTestSuite() {
    delete rows_;
    rows_ = nullptr;
  }
  static std::set<std::string> ids_where(bool (*keep)(const ValidationRow&)) {
    std::set<std::string> out;
    for (const ValidationRow& r : *rows_)
      if (keep(r)) out.insert(r.id);
    return out;
  }
  static std::vector<ValidationRow>* rows_;
};
std::vector<ValidationRow>* ValidationTable::rows_ = nullptr;

// The lines "| `id` | ..." of the docs/validation.md section that starts with `heading`.
std::vector<std::vector<std::string>> doc_table(const std::string& heading) {
  std::ifstream in(EYESIM_SOURCE_DIR "/docs/validation.md");
  std::vector<std::vector<std::string>> out;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) inside = line.rfind(heading, 0) == 0;
    if (!inside || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string cell; std::getline(ss, cell, '|');) {
      const auto b = cell.find_first_not_of(" `"), e = cell.find_last_not_of(" `");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    out.push_back(cells);
  }
  return out;
}

TEST_F(ValidationTable, NoRowFailsOnTheBuiltInModel) {
  for (const ValidationRow& r : *rows_) EXPECT_FALSE(is_failure(r)) << r.id << ": " << r.miss;
}

TEST_F(ValidationTable, TheExactSetOfRows) {
  const std::set<std::string> expected = {
      // engine: kinematics, tissue, Table 1 path lengths
      "listing.torsion_30_30", "listing.torsion_40_40", "tissue.cubic_share_20deg", "path_length.LR",
      "path_length.MR", "path_length.SR", "path_length.IR", "path_length.IO",
      // innervation and Collins' tensions
      "innervation.statics_round_trip", "innervation.listing_unreachable", "listing.free_torsion_worst",
      "tension.primary.LR.tonic", "tension.primary.MR.tonic", "tension.out15.LR.tonic", "tension.out15.MR.tonic",
      "tension.primary.LR.effort", "tension.rise30.LR", "tension.rise30.MR",
      // the main sequence and the plant
      "saccade.peak_velocity.5", "saccade.duration.5", "saccade.landing.5", "saccade.drift.5",
      "saccade.duration.10", "saccade.landing.10", "saccade.drift.10",
      "saccade.peak_velocity.15", "saccade.duration.15", "saccade.landing.15", "saccade.drift.15",
      "saccade.duration.20", "saccade.landing.20", "saccade.drift.20",
      "saccade.peak_velocity.30", "saccade.duration.30", "saccade.landing.30", "saccade.drift.30",
      "plant.time_constant",
      // clinical
      "dose.mr_recession", "dose.lr_resection", "hess.complete_vi_palsy", "surgery.hummelsheim_fraction",
      "hess.secondary_over_primary",
      // clinical fidelity (issue 15)
      "hess.half_vi.vertical_incomitance",
      "hess.half_vi.worst_ipsilateral",
      "hess.half_vi.hypertropia",
      "hess.half_vi.hypertropia_chart",
      "hess.complete_vi.vertical_incomitance",
      "hess.complete_vi.worst_ipsilateral",
      "hess.complete_vi.hypertropia",
      "hess.complete_vi.hypertropia_chart",
      "hess.chronic_vi.primary_et",
      "hess.chronic_iii.primary_xt",
      "hess.chronic_iii.hypotropia",
      "hess.so.primary_ht",
      "hess.so.max_contralateral_down",
      "hess.so.excyclo_down",
      "hess.so.excyclo_primary",
      "hess.so.v_pattern",
      "hess.so_chronic.ht_contralateral_up",
      "hess.so.tilt_difference",
      "hess.normal.tilt_deviation",
      "hess.normal.counter_roll_30",
      "dose.comitant.mr_recession",
      "dose.comitant.lr_resection",
      "dose.comitant.bmr_5_5",
      "surgery.chronic_vi.hummelsheim.change",
      "surgery.chronic_vi.hummelsheim.post_op",
      "surgery.chronic_vi.jensen.change",
      "surgery.chronic_vi.jensen.post_op",
      "surgery.chronic_vi.augmented-vrt.change",
      "surgery.chronic_vi.augmented-vrt.post_op",
      "surgery.chronic_vi.augmented-srt.change",
      "surgery.chronic_vi.augmented-srt.post_op",
      // OpenSim cross-check
      "opensim.upat_v4.controls.r_eye_add_abd.rms", "opensim.upat_v4.controls.r_eye_add_abd.max",
      "opensim.upat_v4.controls.r_eye_sup_inf.rms", "opensim.upat_v4.controls.r_eye_sup_inf.max",
      "opensim.upat_v4.controls.r_eye_inc_exc.rms", "opensim.upat_v4.controls.r_eye_inc_exc.max",
      "opensim.upat_v4.controls.activation.max",
      "opensim.upat_v4.activations.r_eye_add_abd.rms", "opensim.upat_v4.activations.r_eye_add_abd.max",
      "opensim.upat_v4.activations.r_eye_sup_inf.rms", "opensim.upat_v4.activations.r_eye_sup_inf.max",
      "opensim.upat_v4.activations.r_eye_inc_exc.rms", "opensim.upat_v4.activations.r_eye_inc_exc.max",
      "opensim.upat_v4.full_lr_peak_speed"};
  EXPECT_EQ(ids_where([](const ValidationRow&) { return true; }), expected);
  EXPECT_EQ(ids_where([](const ValidationRow&) { return true; }).size(), rows_->size()) << "duplicate row ids";
}

// The LIMIT rows are exactly the reviewed table: an entry whose row came back into tolerance is
// stale (remove it here, from known_limitations.cpp and from docs/validation.md).
TEST_F(ValidationTable, TheLimitRowsAreExactlyTheReviewedTable) {
  std::set<std::string> table;
  for (const KnownLimitation& k : known_limitations()) table.insert(std::string(k.id));
  EXPECT_EQ(table.size(), known_limitations().size()) << "an id twice in the table";
  EXPECT_EQ(ids_where([](const ValidationRow& r) { return r.limitation; }), table);
  const std::set<std::string> expected = {"listing.free_torsion_worst", "tension.out15.MR.tonic",
                                          "tension.primary.LR.effort",  "saccade.peak_velocity.5",
                                          "dose.lr_resection",          "hess.complete_vi_palsy",
                                          "surgery.hummelsheim_fraction",
                                          "hess.half_vi.vertical_incomitance",
                                          "hess.half_vi.worst_ipsilateral",
                                          "hess.complete_vi.vertical_incomitance",
                                          "hess.chronic_vi.primary_et",
                                          "hess.chronic_iii.primary_xt",
                                          "hess.chronic_iii.hypotropia",
                                          "hess.so.v_pattern",
                                          "hess.so_chronic.ht_contralateral_up",
                                          "dose.comitant.mr_recession",
                                          "dose.comitant.lr_resection",
                                          "surgery.chronic_vi.hummelsheim.post_op",
                                          "surgery.chronic_vi.jensen.post_op",
                                          "surgery.chronic_vi.augmented-vrt.change",
                                          "surgery.chronic_vi.augmented-vrt.post_op",
                                          "surgery.chronic_vi.augmented-srt.post_op",
};
  EXPECT_EQ(table, expected);
  for (const ValidationRow& r : *rows_)
    if (r.limitation) {
      EXPECT_FALSE(r.miss.empty()) << r.id;
      EXPECT_FALSE(r.limitation_reason.empty()) << r.id;
    }
}

TEST_F(ValidationTable, TheCalibrationRows) {
  const std::set<std::string> expected = {"tension.primary.LR.tonic", "tension.primary.MR.tonic",
                                          "tension.out15.LR.tonic", "tension.out15.MR.tonic", "plant.time_constant",
                                          "hess.normal.counter_roll_30"};
  EXPECT_EQ(ids_where([](const ValidationRow& r) { return r.kind == RowKind::Calibration; }), expected);
}

TEST_F(ValidationTable, TheInformationalRows) {
  const std::set<std::string> expected = {"tissue.cubic_share_20deg", "path_length.LR", "path_length.IO",
                                          "opensim.upat_v4.full_lr_peak_speed"};
  EXPECT_EQ(ids_where([](const ValidationRow& r) { return r.informational; }), expected);
}

// docs/validation.md prints the same reviewed table (id, direction) and the same calibration rows.
TEST(ValidationDocs, TheDocsShowTheReviewedTableAndTheCalibrationRows) {
  std::map<std::string, std::string> docs, code;
  for (const auto& cells : doc_table("## Known limitations")) {
    ASSERT_GE(cells.size(), 3u);
    docs[cells[0]] = cells[1];
  }
  for (const KnownLimitation& k : known_limitations())
    code[std::string(k.id)] = k.direction == Miss::Above ? "above" : "below";
  EXPECT_EQ(docs, code);
  std::set<std::string> calibration;
  for (const auto& cells : doc_table("## Calibration rows")) calibration.insert(cells[0]);
  EXPECT_EQ(calibration, (std::set<std::string>{"tension.primary.LR.tonic", "tension.primary.MR.tonic",
                                                "tension.out15.LR.tonic", "tension.out15.MR.tonic",
                                                "plant.time_constant", "hess.normal.counter_roll_30"}));
}

}  // namespace
}  // namespace eyesim
