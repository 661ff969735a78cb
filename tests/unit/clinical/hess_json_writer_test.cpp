// The Hess answer's JSON writer (clinical/src/serialize/pretty_json.hpp, hess_writers.cpp): docs/api.md
// promises POST /api/hess returns exactly what `eyesim hess --json` prints, and both print
// write_hess_json. It streams the text instead of building an nlohmann document; the bytes must be
// the document's dump(2), character for character: every example patient and scenario, an overlay,
// a tilt, PD units, and a hand-made answer with every branch (a point that did not converge, an
// unreachable one, failures, warnings, no reading, strings that need escaping, a non-finite number).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "../../../clinical/src/serialize/hess_json.hpp"
#include "example_requests.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_hess.hpp"
#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

std::string dumped(const HessResult& r) { return hess_json(r).dump(2) + "\n"; }

TEST(HessJsonWriter, EveryExamplePatientIsTheDocumentsDumpByteForByte) {
  test::for_each_example_request([](HessRequest& rq, const std::string& label) {
    rq.pd_units = rq.patient.patient.scenarios.size() % 2 == 1;  // with pre-op an even number of charts sets: PD
    const HessResult r = run_hess_request(rq);
    EXPECT_EQ(write_hess_json(r), dumped(r)) << label;
  });
  HessRequest rq;
  rq.patient = load_patient_input("l-iv-palsy");
  rq.options.head_tilt = units::deg_to_rad(-20);
  rq.fixing = {Side::Left};  // one chart: no reading
  const HessResult r = run_hess_request(rq);
  EXPECT_FALSE(r.reading);
  EXPECT_EQ(write_hess_json(r), dumped(r));
}

HessPoint point(bool converged, bool reachable) {
  HessPoint p;
  p.field = converged ? "inner" : "outer";
  p.target = {units::deg_to_rad(15), units::deg_to_rad(-15)};
  p.converged = converged;
  p.reachable = reachable;
  p.message = converged ? "" : "the fixing eye's equilibrium did not converge";
  p.intended = {0.3, -0.25};
  p.fixing_eye = {{0.26, -0.27}, -0.0};
  p.following_eye = {{0.2, -0.1}, 1e-7};
  p.hd = 1.0 / 3.0;
  p.vd = -1e-300;
  p.torsion = 0;
  p.fixation_error = reachable ? 1e-9 : 0.0123;
  return p;
}

HessResult every_branch() {
  HessResult r;
  r.patient_id = "x-1";
  r.patient_name = "Tab\there, \"quoted\", back\\slash, caf\xc3\xa9, \x01";
  r.model_name = "default";
  r.scenario = "pre-op";
  r.innervation_law = "tonic";
  r.head_tilt = units::deg_to_rad(12.5);
  r.pd_units = true;
  for (Side F : {Side::Right, Side::Left}) {
    HessChart ch;
    ch.fixing = F;
    ch.plotted = other_side(F);
    ch.points = {point(true, true), point(true, false), point(false, false)};
    r.charts.push_back(ch);
    r.squint_tables.push_back(compute_squint_table(ch));
  }
  r.squint_tables[1][1][1] = SquintCell{{0, 0}, true, 0.01, -0.02, 0.03, false};
  r.squint_tables[1][2][0] = SquintCell{{0, 0}, false, 0.01, -0.02, 0.03, true};
  r.reading = HessReading{"A reading.\nTwo lines.", true, std::nullopt, "", std::nullopt, "right gaze"};
  r.overlay = {r.charts[0]};
  r.overlay_scenario = "post-op";
  r.warnings = {"first", "second \"one\""};
  r.failures = {{Side::Left, {0.1, -0.2}, "the following eye's equilibrium did not converge"}};
  return r;
}

TEST(HessJsonWriter, EveryBranchIsTheDocumentsDumpByteForByte) {
  HessResult r = every_branch();
  EXPECT_EQ(write_hess_json(r), dumped(r));
  r.reading->paretic = Side::Left;
  r.overlay.clear();
  r.warnings.clear();
  r.failures.clear();
  EXPECT_EQ(write_hess_json(r), dumped(r));
  r.charts.clear();
  r.squint_tables.clear();
  r.reading.reset();
  EXPECT_EQ(write_hess_json(r), dumped(r));
  // Parsed back, the numbers are the doubles written (nlohmann's shortest round-trip form).
  const HessResult b = every_branch();
  const auto j = nlohmann::json::parse(write_hess_json(b));
  EXPECT_EQ(j["charts"][0]["points"][0]["deviation"]["hd"].get<double>(), units::rad_to_deg(1.0 / 3.0));
  EXPECT_EQ(j["patient_name"].get<std::string>(), b.patient_name);
}

TEST(HessJsonWriter, NonFiniteNumberThrowsTheSameErrorNamingItsPath) {
  HessResult r = every_branch();
  r.charts[1].points[0].following_eye.torsion = std::numeric_limits<double>::quiet_NaN();
  std::string old_message, new_message;
  try {
    (void)dumped(r);
  } catch (const NonFiniteError& e) {
    old_message = e.what();
  }
  try {
    (void)write_hess_json(r);
  } catch (const NonFiniteError& e) {
    new_message = e.what();
  }
  EXPECT_NE(old_message, "");
  EXPECT_NE(old_message.find("charts[1].points[0].following_eye.torsion"), std::string::npos) << old_message;
  EXPECT_EQ(new_message, old_message);
}

TEST(HessJsonWriter, InvalidUtf8ThrowsAsTheDocumentsDump) {
  HessResult r = every_branch();
  r.warnings = {"bad \xff byte"};
  EXPECT_THROW((void)dumped(r), nlohmann::json::type_error);
  EXPECT_THROW((void)write_hess_json(r), nlohmann::json::type_error);
}

}  // namespace
}  // namespace eyesim::clinical
