// A patient's edited eyes exported for OpenSim (engine/src/interop/osim_export.cpp, `eyesim export osim
// --patient`): an OpenSim user who loads the file gets this patient's mechanics — the palsied cap,
// the restricted muscle's passive stiffness, the operated geometry — in each eye separately.
#include <gtest/gtest.h>

#include <cmath>

#include "eyesim/clinical/patient.hpp"
#include "eyesim/clinical/patient_eyes.hpp"
#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/osim_export.hpp"
#include "eyesim/engine/osim_import.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim {
namespace {

constexpr double kFieldTolerance = 1e-15;  // relative; the file's mappings round in the last bits
constexpr double kPoseTolerance = 1e-9;    // rad; the round trip's statics and dynamics

OculomotorModel patient_model(const std::string& id, const std::string& scenario) {
  const clinical::PatientEyes eyes = clinical::build_patient_eyes(clinical::load_patient(id), scenario);
  OculomotorModel m = eyes.base;
  m.right = eyes.right.model;
  m.left = eyes.left.model;
  // What OpenSim has exactly: the per-coordinate tissue law, and no burst force reserve (an OpenSim
  // activation stops at 1; the export warns and drops it, tested in osim_export_test).
  m.right.tissue.law = m.left.tissue.law = TissueLaw::FickCoordinates;
  for (EyeModel* e : {&m.right, &m.left})
    for (Muscle mu : kAllMuscles) e->muscles[mu].burst_reserve = 1.0;
  return m;
}

void expect_close(double want, double got, const std::string& what) {
  EXPECT_LE(std::abs(want - got), kFieldTolerance * std::abs(want)) << what << ": " << want << " vs " << got;
}

struct Case {
  const char* patient;
  const char* scenario;
};

class OsimExportPatient : public ::testing::TestWithParam<Case> {};

// Every muscle's effective parameters (F_max·k_a, F_max·k_p, cap, the curves' length origin
// l_ts + δ·l_opt, geometry) come back, the two eyes differ as the patient's do, and statics and
// a 10° pulse-step of the patient's eyes agree to 1e-9 rad.
TEST_P(OsimExportPatient, RoundTripKeepsThePatientsMechanics) {
  const OculomotorModel m = patient_model(GetParam().patient, GetParam().scenario);
  const OsimExport e = export_osim_model(m);
  EXPECT_TRUE(e.warnings.empty());
  const OsimImport back = parse_osim_model(e.xml, "patient.osim");
  ASSERT_TRUE(back.both_muscled);
  bool eyes_differ = false;
  for (Side s : {Side::Right, Side::Left})
    for (Muscle mu : kAllMuscles) {
      const MuscleParameters &w = m.eye(s).muscles[mu], &g = back.model.eye(s).muscles[mu];
      const std::string what = std::string(side_name(s)) + " " + std::string(muscle_name(mu));
      expect_close(w.max_isometric_force * w.active_force_scale, g.max_isometric_force * g.active_force_scale, what + " F·k_a");
      expect_close(w.max_isometric_force * w.passive_force_scale, g.max_isometric_force * g.passive_force_scale,
                   what + " F·k_p");
      EXPECT_EQ(g.activation_cap, w.activation_cap) << what;
      EXPECT_EQ(g.tendon_slack_length, w.tendon_slack_length + w.curve_length_offset * w.optimal_fiber_length) << what;
      EXPECT_LE((g.p_OPul - w.p_OPul).norm(), kFieldTolerance * w.p_OPul.norm()) << what;
      EXPECT_LE((g.p_EIns - w.p_EIns).norm(), kFieldTolerance * w.p_EIns.norm()) << what;
      const MuscleParameters& mirror = m.eye(other_side(s)).muscles[mu];
      eyes_differ |= w.activation_cap != mirror.activation_cap || w.passive_force_scale != mirror.passive_force_scale ||
                     w.p_EIns.y() != mirror.p_EIns.y() || w.tendon_slack_length != mirror.tendon_slack_length;
    }
  EXPECT_TRUE(eyes_differ);  // the patient's eyes are not mirror images, and the file keeps that

  EquilibriumOptions tight;
  tight.tolerance = 1e-14;
  tight.max_iterations = 200;
  for (Side s : {Side::Right, Side::Left})
    for (const MuscleActivations& a : {MuscleActivations{{0.2, 0.2, 0.2, 0.2, 0.2, 0.2}},
                                       MuscleActivations{{0.4, 0.1, 0.3, 0.15, 0.1, 0.35}},
                                       MuscleActivations{{0.1, 0.4, 0.1, 0.4, 0.35, 0.1}}}) {
      const auto x = solve_equilibrium(m.eye(s), a, tight), y = solve_equilibrium(back.model.eye(s), a, tight);
      ASSERT_TRUE(x.converged() && y.converged());
      EXPECT_NEAR(x.pose.h, y.pose.h, kPoseTolerance);
      EXPECT_NEAR(x.pose.v, y.pose.v, kPoseTolerance);
      EXPECT_NEAR(x.pose.t, y.pose.t, kPoseTolerance);
    }
  PulseStep p;
  p.to = GazeDirection{units::deg_to_rad(10), 0};
  p.pulse_width = 0.03;
  const ExcitationFunction u = make_pulse_step(m.right, m.left, p);
  SimulationOptions o;
  o.accuracy = 1e-7;
  const auto X = simulate(m.right, m.left, u, 0.2, 200, o), Y = simulate(back.model.right, back.model.left, u, 0.2, 200, o);
  ASSERT_EQ(X.size(), 41u);
  ASSERT_EQ(Y.size(), 41u);
  double worst = 0;
  for (size_t i = 0; i < X.size(); ++i)
    for (const auto& [x, y] : {std::pair{&X[i].right, &Y[i].right}, std::pair{&X[i].left, &Y[i].left}})
      worst = std::max({worst, std::abs(x->pose.h - y->pose.h), std::abs(x->pose.v - y->pose.v),
                        std::abs(x->pose.t - y->pose.t)});
  EXPECT_LT(worst, kPoseTolerance);
}

INSTANTIATE_TEST_SUITE_P(Examples, OsimExportPatient,
                         ::testing::Values(Case{"r-vi-palsy", "pre-op"},      // capped LR
                                           Case{"r-brown", "pre-op"},         // SO passive x8.2: a passive part
                                           Case{"r-ir-restriction", "pre-op"},
                                           Case{"r-esotropia-plan", "post-op"}),  // operated geometry
                         [](const auto& info) {
                           std::string n = std::string(info.param.patient) + "_" + info.param.scenario;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace eyesim
