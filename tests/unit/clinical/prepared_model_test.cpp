// Prepared models (clinical/include/eyesim/clinical/prepared_model.hpp): the server and `eyesim
// batch` compute a request through a model prepared once; the CLI computes it from scratch. A
// clinician must get the same chart from both, to the last bit: every example patient, every
// scenario, both charts, every number of every point, and the same batch output line.
#include <gtest/gtest.h>

#include <cstring>

#include "example_requests.hpp"

#include "eyesim/clinical/prepared_model.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_batch.hpp"
#include "eyesim/clinical/service_hess.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

// Bit for bit (a NaN would differ from itself; no output holds one).
void expect_same(double a, double b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << a << " vs " << b;
}

void expect_same(const HessChart& a, const HessChart& b, const std::string& where) {
  ASSERT_EQ(a.points.size(), b.points.size()) << where;
  for (size_t i = 0; i < a.points.size(); ++i) {
    const HessPoint& p = a.points[i];
    const HessPoint& q = b.points[i];
    const std::string at = where + " point " + std::to_string(i);
    expect_same(p.hd, q.hd, at + " hd");
    expect_same(p.vd, q.vd, at + " vd");
    expect_same(p.torsion, q.torsion, at + " torsion");
    expect_same(p.intended.az, q.intended.az, at + " intended az");
    expect_same(p.intended.el, q.intended.el, at + " intended el");
    expect_same(p.fixing_eye.gaze.az, q.fixing_eye.gaze.az, at + " fixing az");
    expect_same(p.fixing_eye.gaze.el, q.fixing_eye.gaze.el, at + " fixing el");
    expect_same(p.fixing_eye.torsion, q.fixing_eye.torsion, at + " fixing torsion");
    expect_same(p.following_eye.gaze.az, q.following_eye.gaze.az, at + " following az");
    expect_same(p.following_eye.gaze.el, q.following_eye.gaze.el, at + " following el");
    expect_same(p.following_eye.torsion, q.following_eye.torsion, at + " following torsion");
    expect_same(p.fixation_error, q.fixation_error, at + " fixation error");
    for (Muscle m : kAllMuscles) {
      expect_same(p.fixing_activations[m], q.fixing_activations[m], at + " fixing activation");
      expect_same(p.following_activations[m], q.following_activations[m], at + " following activation");
    }
    EXPECT_EQ(p.converged, q.converged) << at;
    EXPECT_EQ(p.reachable, q.reachable) << at;
    EXPECT_EQ(p.message, q.message) << at;
  }
}

void expect_same(const HessResult& a, const HessResult& b, const std::string& where) {
  ASSERT_EQ(a.charts.size(), b.charts.size()) << where;
  for (size_t c = 0; c < a.charts.size(); ++c) expect_same(a.charts[c], b.charts[c], where + " chart " + std::to_string(c));
  ASSERT_EQ(a.overlay.size(), b.overlay.size()) << where;
  for (size_t c = 0; c < a.overlay.size(); ++c) expect_same(a.overlay[c], b.overlay[c], where + " overlay " + std::to_string(c));
  // Tables, reading and failures are computed from the charts: the written JSON holds them all.
  EXPECT_EQ(write_hess_json(a), write_hess_json(b)) << where;
}

const PreparedModels& models() {
  static const PreparedModels m = prepare_builtin_models();
  return m;
}

// Every example patient, pre-op and every scenario, with the overlay of its first scenario: the
// prepared path's charts are the unprepared path's, bit for bit.
TEST(PreparedModel, EveryExamplePatientChartsBitForBitAsWithoutIt) {
  test::for_each_example_request([](const HessRequest& rq, const std::string& label) {
    expect_same(run_hess_request(models(), rq), run_hess_request(rq), label);
  });
}

// The prepared drives are only for the clinic's law without head tilt; any other request (a
// tilt, another tonic level, targets that are not the defaults) must still give the same numbers.
TEST(PreparedModel, OtherLawsTiltsAndTargetsGiveTheSameChartsToo) {
  for (const char* id : {"r-vi-palsy", "l-iv-palsy", "normal", "r-duane-i"}) {
    HessRequest rq;
    rq.patient = load_patient_input(id);
    rq.options.head_tilt = units::deg_to_rad(25);
    expect_same(run_hess_request(models(), rq), run_hess_request(rq), std::string(id) + " tilt");
    rq.options.head_tilt = 0;
    rq.options.innervation.tonic_level = 0.15;
    EXPECT_FALSE(uses_prepared_law(rq.options));
    expect_same(run_hess_request(models(), rq), run_hess_request(rq), std::string(id) + " tonic 0.15");
    rq.options = HessOptions{};
    EXPECT_TRUE(uses_prepared_law(rq.options));
    rq.targets = {{"inner", {units::deg_to_rad(7), units::deg_to_rad(-3)}},
                  {"inner", {units::deg_to_rad(15), units::deg_to_rad(15)}}};
    expect_same(run_hess_request(models(), rq), run_hess_request(rq), std::string(id) + " custom targets");
  }
}

// A prepared eye takes the reference and u0 that building from scratch gives; an eye with its own
// globe radius cannot, and is built from scratch; `healthy` marks exactly the eyes with no edit.
TEST(PreparedModel, EyesTakeThePreparedReferenceOnlyWhenTheyKeepTheModelsGlobe) {
  Patient p = load_patient("r-vi-palsy");
  p.left.globe_radius_mm = 12.5;
  const PatientEyes a = build_patient_eyes(models(), p, "pre-op");
  const PatientEyes b = build_patient_eyes(p, "pre-op");
  ASSERT_NE(a.right.prepared, nullptr);
  EXPECT_EQ(a.left.prepared, nullptr);
  EXPECT_EQ(b.right.prepared, nullptr);
  EXPECT_FALSE(a.right.healthy);  // the VI palsy
  EXPECT_TRUE(a.left.healthy);
  EXPECT_TRUE(b.left.healthy);
  for (Muscle m : kAllMuscles) {
    expect_same(a.right.innervation.primary_command[m], b.right.innervation.primary_command[m], "u0");
    expect_same(a.right.reference.muscles[m].p_EIns.x(), b.right.reference.muscles[m].p_EIns.x(), "insertion");
    expect_same(a.left.reference.muscles[m].p_EIns.x(), b.left.reference.muscles[m].p_EIns.x(), "insertion (12.5 mm globe)");
  }
  HessRequest rq;
  rq.patient.patient = p;
  expect_same(run_hess_request(models(), rq), run_hess_request(rq), "r-vi-palsy, left globe 12.5 mm");
  // One default target per prepared drive, found only by its exact bits.
  const PreparedModel* pm = models().find(p.model);
  ASSERT_NE(pm, nullptr);
  EXPECT_EQ(pm->right.drives.size(), default_hess_targets().size());
  EXPECT_NE(pm->right.find(default_hess_targets()[3].target), nullptr);
  GazeDirection off = default_hess_targets()[3].target;
  off.az = std::nextafter(off.az, 1.0);
  EXPECT_EQ(pm->right.find(off), nullptr);
  // Two probe commands per target, the search's first forward differences (T + 1e-4 rad in az, in
  // el), each bit for bit the command the unprepared search computes there; found by exact bits only.
  EXPECT_EQ(pm->right.probes.size(), 2 * default_hess_targets().size());
  for (const HessTarget& t : default_hess_targets())
    for (const GazeDirection probe : {GazeDirection{t.target.az + 1e-4, t.target.el}, GazeDirection{t.target.az, t.target.el + 1e-4}}) {
      const InnervationResult* u = pm->right.find_command(probe);
      ASSERT_NE(u, nullptr) << t.target.az << " " << t.target.el;
      InnervationOptions law = clinic_innervation_law();
      law.compute_metabolic_rate = false;
      const InnervationResult v = innervate_gaze(pm->right.reference, probe, TorsionRule::Listing, law);
      for (Muscle m : kAllMuscles) expect_same(u->activations[m], v.activations[m], "probe command");
    }
  GazeDirection probe_off{off.az + 1e-4, off.el};
  EXPECT_EQ(pm->right.find_command(probe_off), nullptr);
  EXPECT_EQ(&pm->right.find_command(default_hess_targets()[3].target)->activations,
            &pm->right.find(default_hess_targets()[3].target)->command.activations);
  EXPECT_EQ(models().find("no-such-model"), nullptr);
  EXPECT_EQ(models().find(""), models().find(default_model_name()));
}

// `eyesim batch hess` prepares the models for its run: its lines are the lines of run_batch_line
// without them, character for character (a broken line included).
TEST(PreparedModel, BatchLinesAreTheUnpreparedLines) {
  for (const std::string line : {std::string(R"({"patient_id": "r-sr-palsy", "id": 7})"),
                                 std::string(R"({"patient_id": "r-esotropia-plan", "scenario": "post-op", "units": "pd"})"),
                                 std::string(R"({"patient_id": "normal", "fixing": "left"})"),
                                 std::string(R"({"patient_id": "r-vi-palsy", "targets": [{"az": 15, "el": 0}, {"az": 99, "el": 0}]})")})
    EXPECT_EQ(run_batch_line(models(), BatchCommand::Hess, line, 3), run_batch_line(BatchCommand::Hess, line, 3)) << line;
}

}  // namespace
}  // namespace eyesim::clinical
