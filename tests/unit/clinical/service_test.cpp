// The clinical service layer (clinical/src/service/) and its shared serializers
// (clinical/src/serialize/): what the CLI and the server both call. A clinician would check that
// the squint-angle table holds the chart's own numbers at the right gaze, that a palsy is read as
// one, that bad requests name their field, and that every writer round-trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_hess.hpp"
#include "eyesim/clinical/service_report.hpp"
#include "eyesim/clinical/service_simulate.hpp"
#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/load_model.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

// The JSON writer prints %.17g-exact doubles: read-back values equal the struct's to rounding.
constexpr double kJsonRoundTripDeg = 1e-12;

HessRequest vi_palsy_request() {
  HessRequest rq;
  rq.patient = load_patient_input("r-vi-palsy");
  return rq;
}

// Every cell of each chart's squint table is that chart's inner-field point at the cell's gaze
// (rows el +15/0/-15, columns az -15/0/+15, patient's view).
TEST(ServiceHess, SquintTableHoldsTheChartPointAtEachPosition) {
  const HessResult r = run_hess_request(vi_palsy_request());
  ASSERT_EQ(r.charts.size(), 2u);
  ASSERT_EQ(r.squint_tables.size(), 2u);
  for (size_t c = 0; c < 2; ++c)
    for (size_t row = 0; row < 3; ++row)
      for (size_t k = 0; k < 3; ++k) {
        const auto& cell = r.squint_tables[c][row][k];
        ASSERT_TRUE(cell.has_value());
        EXPECT_NEAR(rad_to_deg(cell->target.az), kSquintTableAzimuthsDeg[k], 1e-9);
        EXPECT_NEAR(rad_to_deg(cell->target.el), kSquintTableElevationsDeg[row], 1e-9);
        const HessPoint* p = find_inner_point(r.charts[c], kSquintTableAzimuthsDeg[k], kSquintTableElevationsDeg[row], false);
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(cell->hd, p->hd);
        EXPECT_EQ(cell->vd, p->vd);
        EXPECT_EQ(cell->torsion, p->torsion);
      }
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.innervation_law, "tonic (a0 = 0.1), Listing torsion");
}

// A right VI palsy reads as a right lateral rectus underaction with an esotropia, and the
// right-eye-plotted table shows eso (+HD) in primary position.
TEST(ServiceHess, PalsyIsReadAndTabled) {
  const HessResult r = run_hess_request(vi_palsy_request());
  ASSERT_TRUE(r.reading.has_value());
  EXPECT_EQ(r.reading->muscle, "right lateral rectus");
  for (size_t c = 0; c < 2; ++c)
    if (r.charts[c].plotted == Side::Right) EXPECT_GT(rad_to_deg(r.squint_tables[c][1][1]->hd), 3);
}

// Only one fixing eye: no reading (it needs both fields); a cell without a point stays empty.
TEST(ServiceHess, OneChartHasNoReadingAndMissingCellsAreEmpty) {
  HessRequest rq = vi_palsy_request();
  rq.fixing = {Side::Left};
  rq.targets = {{"inner", {0, 0}}, {"inner", {deg_to_rad(15), deg_to_rad(15)}}};
  const HessResult r = run_hess_request(rq);
  ASSERT_EQ(r.charts.size(), 1u);
  EXPECT_FALSE(r.reading.has_value());
  EXPECT_TRUE(r.squint_tables[0][1][1].has_value());
  EXPECT_TRUE(r.squint_tables[0][0][2].has_value());  // el +15, az +15
  EXPECT_FALSE(r.squint_tables[0][0][0].has_value());
}

TEST(ServiceHess, BadRequestsNameTheirField) {
  HessRequest rq = vi_palsy_request();
  rq.targets = {{"inner", {0, 0}}, {"custom", {deg_to_rad(50), 0}}};
  try {
    run_hess_request(rq);
    FAIL() << "a target at 50 deg was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "targets/1");
  }
  rq = vi_palsy_request();
  rq.scenario = "fantasy";
  EXPECT_THROW(run_hess_request(rq), InputError);
}

// The JSON keeps DESIGN.md §5's names and the struct's numbers.
TEST(SerializeHess, JsonHasTheDocumentedShape) {
  const HessResult r = run_hess_request(vi_palsy_request());
  const auto j = nlohmann::json::parse(write_hess_json(r));
  EXPECT_EQ(j["patient"], "r-vi-palsy");
  EXPECT_EQ(j["model"], r.model_name);
  ASSERT_EQ(j["charts"].size(), 2u);
  const auto& p = j["charts"][0]["points"][0];
  for (const char* k : {"field", "target", "fixing_eye", "following_eye", "deviation", "reachable"})
    EXPECT_TRUE(p.contains(k)) << k;
  for (const char* k : {"hd", "vd", "torsion", "hd_pd", "vd_pd"}) EXPECT_TRUE(p["deviation"].contains(k)) << k;
  EXPECT_NEAR(p["deviation"]["hd"].get<double>(), rad_to_deg(r.charts[0].points[0].hd), kJsonRoundTripDeg);
  const auto& centre = j["charts"][0]["squint_table"][1][1];
  EXPECT_NEAR(centre["hd_pd"].get<double>(), units::rad_to_pd(r.squint_tables[0][1][1]->hd), kJsonRoundTripDeg);
  EXPECT_EQ(centre["az"].get<double>(), 0.0);
}

TEST(SerializeHess, TextTableUsesTheRequestedUnit) {
  HessRequest rq = vi_palsy_request();
  rq.pd_units = true;
  const std::string pd = write_hess_text(run_hess_request(rq));
  EXPECT_NE(pd.find("deviations in prism dioptres"), std::string::npos);
  EXPECT_EQ(pd.find("-0.0 "), std::string::npos);
  EXPECT_NE(pd.find("squint-angle table"), std::string::npos);
}

// Unknown keys and a non-boolean "ramp" are refused with the JSON path (they used to be ignored).
TEST(Readers, KeyframesRejectUnknownKeysAndNonBooleanRamp) {
  try {
    parse_gaze_keyframes_json(R"([{"t": 0, "az": 0, "el": 0, "ramp": "yes"}])", "--steps f.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--steps f.json: /0/ramp: must be true or false");
  }
  try {
    parse_gaze_keyframes_json(R"([{"t": 0, "az": 0, "el": 0}, {"t": 1, "az": 5, "el": 0, "rmap": true}])", "s");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "s: /1/rmap: unknown key");
  }
  const auto keys = parse_gaze_keyframes_json(R"([{"t": 0, "az": 0, "el": 0}, {"t": 1, "az": 12, "el": -6, "ramp": true}])", "s");
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_TRUE(keys[1].ramp);
  EXPECT_FALSE(keys[0].ramp);
  EXPECT_NEAR(rad_to_deg(keys[1].gaze.az), 12, 1e-12);
  EXPECT_THROW(parse_gaze_keyframes_json(R"([{"t": 0, "az": 45, "el": 0}])", "s"), InputError);
}

TEST(Readers, HessTargetsRejectUnknownKeysAndFarTargets) {
  EXPECT_THROW(parse_hess_targets_json(R"([{"az": 0, "el": 0, "feild": "x"}])", "t"), InputError);
  EXPECT_THROW(parse_hess_targets_json(R"([{"az": 46, "el": 0}])", "t"), InputError);
  const auto t = parse_hess_targets_json(R"([{"az": 10, "el": 5, "field": "mine"}, {"az": -20, "el": 0}])", "t");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].field, "mine");
  EXPECT_EQ(t[1].field, "custom");
}

// The report's comparison lists the change per gaze in the report's unit, after minus before.
TEST(ServiceReport, ComparisonChangesAreAfterMinusBefore) {
  ReportRequest rq;
  rq.patient = load_patient_input("r-esotropia-plan");
  rq.compare_with = "post-op";
  const ReportData d = run_report_request(rq);
  ASSERT_TRUE(d.comparison.has_value());
  ASSERT_EQ(d.change_per_gaze.size(), 9u);
  const HessPoint* before = find_inner_point(d.hess.charts[1], 0, 0, true);
  const HessPoint* after = find_inner_point(d.comparison->charts[1], 0, 0, true);
  ASSERT_TRUE(before && after);
  const auto centre = std::find_if(d.change_per_gaze.begin(), d.change_per_gaze.end(),
                                   [](const GazeChange& c) { return c.target.az == 0 && c.target.el == 0; });
  ASSERT_NE(centre, d.change_per_gaze.end());
  EXPECT_DOUBLE_EQ(centre->hd_change, units::rad_to_pd(after->hd) - units::rad_to_pd(before->hd));
  EXPECT_LT(centre->hd_change, -5);  // the plan corrects an esotropia: less eso after
  EXPECT_FALSE(d.parameter_changes[0].empty() && d.parameter_changes[1].empty());
}

// The engine's preconditions reach the caller as InputError naming the field, before any work.
TEST(ServiceSimulate, EnginePreconditionsAreInputErrors) {
  SimulateRequest rq;
  rq.model = load_model("");
  rq.input = GazeSequenceInput{{{0, {0, 0}, false}}, 0};
  rq.options.accuracy = 0.5;
  try {
    run_simulate_request(rq);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "accuracy");
    EXPECT_NE(std::string(e.what()).find("[1e-09, 0.01]"), std::string::npos) << e.what();
  }
  rq.options.accuracy.reset();
  rq.options.integrator = IntegratorKind::CPodes;
  StorageTable t;
  t.labels = {"time", "right_LR", "right_MR", "right_SR", "right_IR", "right_SO", "right_IO"};
  t.rows = {{0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1}, {1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1}};
  rq.input = StorageInput{t, true, "table"};
  try {
    run_simulate_request(rq);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "prescribed_activations");
  }
  rq.options.integrator = IntegratorKind::Rosenbrock;
  rq.patient = load_patient_input("normal");
  EXPECT_THROW(run_simulate_request(rq), InputError);  // a patient's innervation acts on excitations
}

// A patient's hold: the palsied right eye of a VI palsy rests nasal of the healthy left eye's
// mirror (esotropia in primary position), and the .sto writer reads back with the same columns.
TEST(ServiceSimulate, PatientHoldIsRoutedAndStoReadsBack) {
  SimulateRequest rq;
  rq.patient = load_patient_input("r-vi-palsy");
  rq.input = GazeSequenceInput{{{0, {0, 0}, false}}, 0};
  rq.duration = 0.02;
  rq.rate = 100;
  const SimulateResult r = run_simulate_request(rq);
  ASSERT_FALSE(r.failed_at);
  ASSERT_EQ(r.trajectory.size(), 3u);
  EXPECT_GT(rad_to_deg(r.trajectory.back().right.pose.h), rad_to_deg(r.trajectory.back().left.pose.h) + 2);
  const StorageTable back = parse_storage(write_trajectory(r, TrajectoryFormat::Sto), "<sto>");
  std::vector<std::string> labels = trajectory_columns(r);
  labels[0] = "time";
  EXPECT_EQ(back.labels, labels);
  EXPECT_TRUE(back.in_degrees);
  ASSERT_EQ(back.rows.size(), 3u);
  EXPECT_EQ(back.rows[2][1], rad_to_deg(r.trajectory[2].right.pose.h));  // %.17g round-trips exactly
  const auto j = nlohmann::json::parse(write_trajectory(r, TrajectoryFormat::Json));
  EXPECT_EQ(j["columns"].size(), labels.size());
}

TEST(InnervationLaw, TheClinicsLawIsTonicAndUsedByHess) {
  const InnervationOptions law = clinic_innervation_law();
  EXPECT_EQ(law.objective, InnervationObjective::Tonic);
  EXPECT_EQ(law.tonic_level, 0.1);
  EXPECT_EQ(HessOptions{}.innervation.objective, InnervationObjective::Tonic);
  EXPECT_EQ(describe_innervation_law(law), "tonic (a0 = 0.1), Listing torsion");
}

}  // namespace
}  // namespace eyesim::clinical
