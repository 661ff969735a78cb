// Every row of `eyesim validate` for the default model must pass or be a reviewed known limitation,
// and the table must be complete (each check reports a finite number and names its source). How a
// row is classified (pass / FAIL / LIMIT) is checked on small hand-made rows.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/engine/validation.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

TEST(EngineValidation, AllRowsPassOnTheDefaultModel) {
  const std::vector<ValidationRow> rows = run_engine_validation(test::default_model());
  ASSERT_GE(rows.size(), 10u);
  for (const ValidationRow& r : rows) {
    SCOPED_TRACE(r.id);
    EXPECT_TRUE(std::isfinite(r.ours));
    EXPECT_FALSE(r.source.empty());
    EXPECT_GE(r.tolerance, 0);
    if (r.informational) continue;
    if (r.limitation) {
      // A known limitation is a real disagreement, listed in the reviewed table, with a computed
      // miss and the table's reason.
      EXPECT_FALSE(r.pass);
      EXPECT_FALSE(r.miss.empty());
      EXPECT_FALSE(r.limitation_reason.empty());
      continue;
    }
    EXPECT_TRUE(r.pass) << r.quantity << ": " << r.miss;
    EXPECT_FALSE(is_failure(r));
  }
}

ValidationRow band_row(const std::string& id, double ours) {
  ValidationRow r = make_validation_row(id, "a speed", "deg/s", ours, 213, 29, "test", "");
  r.above_word = "too fast";
  r.below_word = "too slow";
  return r;
}

// A row out of tolerance fails unless its id is in the reviewed table and it misses in the
// table's direction; the note says by how much, from the numbers.
TEST(EngineValidation, OnlyAListedMissInItsDirectionIsALimitation) {
  std::vector<ValidationRow> rows{band_row("saccade.peak_velocity.5", 250),   // listed, too fast: LIMIT
                                  band_row("saccade.peak_velocity.5", 150),   // listed, but too slow: FAIL
                                  band_row("saccade.peak_velocity.15", 250),  // not listed: FAIL
                                  band_row("saccade.peak_velocity.5", 220)};  // listed, in the band: pass
  apply_known_limitations(rows);
  EXPECT_TRUE(rows[0].limitation);
  EXPECT_FALSE(is_failure(rows[0]));
  EXPECT_STREQ(row_status(rows[0]), "LIMIT");
  EXPECT_EQ(rows[0].miss, "too fast by 8 deg/s (ours 250, band 184 to 242 deg/s)");
  EXPECT_FALSE(rows[0].limitation_reason.empty());
  EXPECT_FALSE(rows[1].limitation);
  EXPECT_TRUE(is_failure(rows[1]));
  EXPECT_EQ(rows[1].miss, "too slow by 34 deg/s (ours 150, band 184 to 242 deg/s)");
  EXPECT_TRUE(rows[1].limitation_reason.empty());
  EXPECT_TRUE(is_failure(rows[2]));
  EXPECT_STREQ(row_status(rows[2]), "FAIL");
  EXPECT_TRUE(rows[3].pass);
  EXPECT_FALSE(rows[3].limitation);
  EXPECT_TRUE(rows[3].miss.empty());
  EXPECT_STREQ(row_status(rows[3]), "pass");
}

// A one-sided check fails at or below its bound, and a NaN fails whatever the table says.
TEST(EngineValidation, LowerBoundsAndNaNsFail) {
  std::vector<ValidationRow> rows{
      make_lower_bound_row("tension.rise30.LR", "rise", "g", -2, 0, "test", ""),
      make_lower_bound_row("tension.rise30.LR", "rise", "g", 0.5, 0, "test", ""),
      band_row("saccade.peak_velocity.5", std::numeric_limits<double>::quiet_NaN())};
  apply_known_limitations(rows);
  EXPECT_TRUE(is_failure(rows[0]));
  EXPECT_EQ(rows[0].miss, "not above 0 g (ours -2 g, short by 2 g)");
  EXPECT_TRUE(rows[1].pass);
  EXPECT_TRUE(is_failure(rows[2]));
  EXPECT_EQ(rows[2].miss, "not computed (not a finite number)");
}

// UPAT states its tissue in N·m/rad (Simulation.cpp: 0.002225 N·m/rad and 34.5297e-4 N·m/rad³)
// from 0.33 g/deg and 1.56e-4 g/deg³ at the 12 mm globe: the model loader's g/deg -> N·m/rad
// conversion (the cubic with its 1e-4 factor) must give the same numbers. (These were once rows of
// `eyesim validate` that converted the literals beside the loader instead of through it.)
TEST(EngineValidation, TheLoadersTissueConversionGivesUpatsNumbers) {
  std::ifstream in(EYESIM_SOURCE_DIR "/engine/models/openeyesim-2016.json");
  ASSERT_TRUE(in);
  auto j = nlohmann::json::parse(in);
  j["orbital_tissue"]["k_p_g_per_deg"] = 0.33;
  const OculomotorModel m = parse_model_json(j.dump(), "upat-tissue");
  ASSERT_DOUBLE_EQ(m.right.globe_radius, 12e-3);
  // UPAT prints 0.002225 (four significant digits: half a unit of the last is 5e-7) and
  // 34.5297e-4, whose sixth digit is off the exact conversion (3.45298e-3: its constants were
  // rounded), so that one is compared to five significant digits. Either still catches a missing
  // 1e-4 factor or a wrong power of 180/pi by orders of magnitude.
  constexpr double kLinearTolerance = 0.5e-6;  // N·m/rad
  constexpr double kCubicTolerance = 0.5e-7;   // N·m/rad³
  EXPECT_NEAR(m.right.tissue.k_linear, 0.002225, kLinearTolerance);
  EXPECT_NEAR(m.right.tissue.k_cubic, 34.5297e-4, kCubicTolerance);
}

}  // namespace
}  // namespace eyesim
