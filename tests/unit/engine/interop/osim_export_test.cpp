// Export of eyesim models as OpenSim models (engine/src/interop/osim_export.cpp): what an OpenSim user
// loads is our model — export, import and the same parameters, the same statics and the same
// dynamics come back; what cannot be exact is refused or announced.
#include "eyesim/engine/osim_export.hpp"

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cmath>
#include <filesystem>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/engine/excitation.hpp"
#include "eyesim/engine/osim_import.hpp"
#include "eyesim/engine/statics.hpp"
#include "test_support.hpp"

namespace eyesim {
namespace {

using test::deg;

const std::string kV4 = std::string(EYESIM_SOURCE_DIR) + "/data/upat/UPAT_Eye_Model_Passive_Pulleys_v4.osim";

// Relative agreement of one number after the file's mappings (a frame translation of the ground
// points, (F1 + F2)/F1 for a passive part): a few ulp.
constexpr double kFieldTolerance = 1e-15;
// Poses of the round trip [rad]: the two models differ by rounding (~1e-16 relative), statics
// is solved to 1e-14 N·m and dynamics run with a tight integrator, so 1e-9 has a wide margin.
constexpr double kPoseTolerance = 1e-9;

void expect_rel(double expected, double got, const std::string& what) {
  EXPECT_LE(std::abs(expected - got), kFieldTolerance * std::max(std::abs(expected), 1e-300)) << what << ": " << expected
                                                                                                << " vs " << got;
}
void expect_vec(const Vec3& expected, const Vec3& got, const std::string& what) {
  EXPECT_LE((expected - got).norm(), kFieldTolerance * expected.norm()) << what;
}

// The eye as the file represents it (docs/interop.md §Export): δ folded into the tendon slack
// length, F_max·k_a with the passive part k_p/k_a, the tissue law the file's, OpenSim's "unset"
// curve properties as the importer fills them, no metabolic parameters.
EyeModel as_exported(EyeModel e) {
  for (Muscle mu : kAllMuscles) {
    MuscleParameters& p = e.muscles[mu];
    p.tendon_slack_length = p.tendon_slack_length + p.curve_length_offset * p.optimal_fiber_length;
    p.curve_length_offset = 0;
    p.passive_force_scale = p.passive_force_scale / p.active_force_scale;
    p.max_isometric_force = p.active_force_scale * p.max_isometric_force;
    p.active_force_scale = 1;
    if (p.passive_force_length.stiffness_at_one_norm_force <= 0) {
      p.passive_force_length.stiffness_at_one_norm_force = 0;
      p.passive_force_length.stiffness_at_low_force = 0;
      p.passive_force_length.curviness = -1;
    }
    auto& t = p.tendon_force_length;
    if (t.stiffness_at_one_norm_force <= 0 && !(t.norm_force_at_toe_end == 2.0 / 3.0 && t.curviness == 0.5))
      t.stiffness_at_one_norm_force = 1.375 / t.strain_at_one_norm_force;
  }
  e.tissue.law = TissueLaw::FickCoordinates;
  e.metabolics = MetabolicParameters{};
  return e;
}

// Every field of every muscle, and the eye's own, against the exported form.
void expect_same_eye(const EyeModel& original, const EyeModel& got) {
  const EyeModel want = as_exported(original);
  const std::string eye(side_name(want.side));
  EXPECT_EQ(got.side, want.side);
  EXPECT_EQ(got.globe_radius, want.globe_radius) << eye;
  EXPECT_EQ(got.globe_mass, want.globe_mass) << eye;
  EXPECT_EQ(got.activation_time_constant, want.activation_time_constant) << eye;
  EXPECT_EQ(got.deactivation_time_constant, want.deactivation_time_constant) << eye;
  EXPECT_EQ(got.tissue.law, want.tissue.law) << eye;
  EXPECT_EQ(got.tissue.k_linear, want.tissue.k_linear) << eye;
  EXPECT_EQ(got.tissue.k_cubic, want.tissue.k_cubic) << eye;
  EXPECT_EQ(got.tissue.viscosity, want.tissue.viscosity) << eye;
  for (Muscle mu : kAllMuscles) {
    const MuscleParameters &w = want.muscles[mu], &g = got.muscles[mu];
    const std::string m = eye + " " + std::string(muscle_name(mu));
    expect_vec(w.p_OOri, g.p_OOri, m + " origin");
    expect_vec(w.p_OPul, g.p_OPul, m + " pulley");
    expect_vec(w.p_EIns, g.p_EIns, m + " insertion");
    EXPECT_EQ(g.max_isometric_force, w.max_isometric_force) << m;
    EXPECT_EQ(g.optimal_fiber_length, w.optimal_fiber_length) << m;
    EXPECT_EQ(g.tendon_slack_length, w.tendon_slack_length) << m;
    EXPECT_EQ(g.max_contraction_velocity, w.max_contraction_velocity) << m;
    EXPECT_EQ(g.activation_cap, w.activation_cap) << m;
    EXPECT_EQ(g.active_force_scale, w.active_force_scale) << m;
    expect_rel(w.passive_force_scale, g.passive_force_scale, m + " passive_force_scale");
    EXPECT_EQ(g.curve_length_offset, w.curve_length_offset) << m;
    EXPECT_EQ(g.rigid_tendon, w.rigid_tendon) << m;
    if (!w.rigid_tendon) EXPECT_EQ(g.fiber_damping, w.fiber_damping) << m;
    EXPECT_EQ(g.active_force_length, w.active_force_length) << m;
    EXPECT_EQ(g.passive_force_length, w.passive_force_length) << m;
    EXPECT_EQ(g.force_velocity, w.force_velocity) << m;
    EXPECT_EQ(g.tendon_force_length, w.tendon_force_length) << m;
  }
}

// The default model in the terms OpenSim has exactly: the per-coordinate tissue law and no burst
// force reserve (an OpenSim activation stops at 1).
OculomotorModel with_fick_tissue(OculomotorModel m) {
  m.right.tissue.law = m.left.tissue.law = TissueLaw::FickCoordinates;
  for (EyeModel* e : {&m.right, &m.left})
    for (Muscle mu : kAllMuscles) e->muscles[mu].burst_reserve = 1.0;
  return m;
}

OsimImport round_trip(const OculomotorModel& m, std::vector<std::string>* warnings = nullptr) {
  const OsimExport e = export_osim_model(m);
  if (warnings) *warnings = e.warnings;
  return parse_osim_model(e.xml, "exported.osim");
}

// Statics of several innervations (primary tonus, into each field, an oblique corner, a palsied
// pattern) and a 10° pulse-step of both eyes: the same poses from the model and from its file.
void expect_same_behaviour(const OculomotorModel& a, const OculomotorModel& b) {
  EquilibriumOptions tight;
  tight.tolerance = 1e-14;  // N·m; far below the 1e-10 default, so the iteration counts cannot differ by a step
  tight.max_iterations = 200;
  const MuscleActivations kInputs[] = {{{0.2, 0.2, 0.2, 0.2, 0.2, 0.2}}, {{0.6, 0.05, 0.2, 0.2, 0.3, 0.3}},
                                       {{0.1, 0.5, 0.6, 0.05, 0.1, 0.5}}, {{0.3, 0.2, 0.05, 0.5, 0.6, 0.1}},
                                       {{0.0, 0.4, 0.2, 0.2, 0.2, 0.2}}};
  for (Side s : {Side::Right, Side::Left})
    for (const auto& act : kInputs) {
      const EquilibriumResult x = solve_equilibrium(a.eye(s), act, tight), y = solve_equilibrium(b.eye(s), act, tight);
      ASSERT_TRUE(x.converged() && y.converged()) << side_name(s);
      EXPECT_NEAR(x.pose.h, y.pose.h, kPoseTolerance) << side_name(s);
      EXPECT_NEAR(x.pose.v, y.pose.v, kPoseTolerance) << side_name(s);
      EXPECT_NEAR(x.pose.t, y.pose.t, kPoseTolerance) << side_name(s);
    }
  // One excitation (from the original model's innervation) drives both plants.
  PulseStep p;
  p.from = GazeDirection{0, 0};
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = 0.03;
  const ExcitationFunction u = make_pulse_step(a.right, a.left, p);
  SimulationOptions o;
  o.accuracy = 1e-7;
  double failed_x = -1, failed_y = -1;
  const auto X = simulate(a.right, a.left, u, 0.2, 200, o, &failed_x), Y = simulate(b.right, b.left, u, 0.2, 200, o, &failed_y);
  EXPECT_EQ(failed_x, -1);
  EXPECT_EQ(failed_y, -1);
  ASSERT_EQ(X.size(), Y.size());
  ASSERT_EQ(X.size(), 41u);
  double worst = 0;
  for (size_t i = 0; i < X.size(); ++i)
    for (const auto& [x, y] : {std::pair{&X[i].right, &Y[i].right}, std::pair{&X[i].left, &Y[i].left}})
      worst = std::max({worst, std::abs(x->pose.h - y->pose.h), std::abs(x->pose.v - y->pose.v),
                        std::abs(x->pose.t - y->pose.t)});
  EXPECT_LT(worst, kPoseTolerance);
  EXPECT_GT(std::abs(X.back().right.pose.h), deg(5));  // it did saccade
}

// The inverse frame map undoes the forward one on every axis and on a general vector.
TEST(OsimFrame, InverseAxesMapComposesToIdentity) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(eyesim_to_osim_axes(osim_to_eyesim_axes(Vec3::Unit(k))), Vec3::Unit(k));
    EXPECT_EQ(osim_to_eyesim_axes(eyesim_to_osim_axes(Vec3::Unit(k))), Vec3::Unit(k));
  }
  const Vec3 v(0.0123, -0.0045, 0.0678);
  EXPECT_EQ(osim_to_eyesim_axes(eyesim_to_osim_axes(v)), v);
  EXPECT_EQ(eyesim_to_osim_axes(osim_to_eyesim_axes(v)), v);
  EXPECT_EQ(eyesim_to_osim_axes(Vec3::UnitX()), Vec3::UnitZ());  // subject's right -> OpenSim Z
}

// The imported UPAT v4 (its file's per-coordinate tissue): both eyes written with their muscles,
// read back field for field, and the same physics.
TEST(OsimExport, UpatV4RoundTripIsExact) {
  const OculomotorModel upat = load_osim_model(kV4);
  std::vector<std::string> warnings;
  const OsimImport back = round_trip(upat, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_TRUE(back.both_muscled);
  EXPECT_TRUE(back.warnings.empty());
  EXPECT_EQ(back.model.interpupillary_distance, upat.interpupillary_distance);
  EXPECT_EQ(back.muscle_names[Muscle::LR], "r_Lateral_Rectus");
  EXPECT_EQ(back.other_muscle_names[Muscle::IO], "l_Inferior_Oblique");
  EXPECT_EQ(back.model.opensim_names[1].muscles[Muscle::IO], "l_Inferior_Oblique");  // .sto columns of the left eye
  EXPECT_EQ(back.model.opensim_names[1].coordinates[0], "l_eye_add_abd");
  expect_same_eye(upat.right, back.model.right);
  expect_same_eye(upat.left, back.model.left);
  expect_same_behaviour(upat, back.model);
}

// UPAT v4 with every tendon elastic (δ = 0, as imported): written as OpenSim's compliant Millard muscle
// with its fibre damping and read back the same, fields and the pulse–step to 1e-9 rad.
TEST(OsimExport, ElasticTendonsRoundTripExactly) {
  OculomotorModel upat = load_osim_model(kV4);
  for (EyeModel* eye : {&upat.right, &upat.left})
    for (Muscle mu : kAllMuscles) {
      eye->muscles[mu].rigid_tendon = false;
      eye->muscles[mu].fiber_damping = 0.2;
    }
  std::vector<std::string> warnings;
  const OsimImport back = round_trip(upat, &warnings);
  expect_same_eye(upat.right, back.model.right);
  expect_same_eye(upat.left, back.model.left);
  PulseStep p;
  p.to = GazeDirection{deg(10), 0};
  p.pulse_width = 0.03;
  const ExcitationFunction u = make_pulse_step(upat.right, upat.left, p);
  SimulationOptions o;
  o.accuracy = 1e-7;
  o.simulate_left = false;
  const auto X = simulate(upat.right, upat.left, u, 0.06, 200, o), Y = simulate(back.model.right, back.model.left, u, 0.06, 200, o);
  ASSERT_EQ(X.size(), Y.size());
  for (std::size_t i = 0; i < X.size(); ++i) EXPECT_NEAR(X[i].right.pose.h, Y[i].right.pose.h, kPoseTolerance);
  EXPECT_GT(std::abs(X.back().right.pose.h - X.front().right.pose.h), deg(1));  // it moved (2.4° by 60 ms)
  // With a curve offset δ the compliant muscle has no exact counterpart: refused by name.
  OculomotorModel ours = with_fick_tissue(test::default_model());
  ours.right.muscles[Muscle::LR].rigid_tendon = false;
  EXPECT_THROW(export_osim_model(ours), InputError);
}

// Our default model with the per-coordinate tissue law: its curve offset δ becomes tendon slack
// (the curves are read at the same l~), and statics and dynamics agree to 1e-9 rad.
TEST(OsimExport, DefaultModelWithFickTissueRoundTripIsExact) {
  const OculomotorModel m = with_fick_tissue(test::default_model());
  bool any_offset = false;
  for (Muscle mu : kAllMuscles) any_offset |= m.right.muscles[mu].curve_length_offset != 0;
  ASSERT_TRUE(any_offset);  // the test exercises the δ mapping
  std::vector<std::string> warnings;
  const OsimImport back = round_trip(m, &warnings);
  EXPECT_TRUE(warnings.empty());
  expect_same_eye(m.right, back.model.right);
  expect_same_eye(m.left, back.model.left);
  expect_same_behaviour(m, back.model);
}

// Edited eyes that differ (as a patient's do): a capped LR (palsy), a stiffened IR (restriction:
// k_p > k_a, a passive part), a weakened SR with a stiffer passive (k_a < k_p < 1), other
// geometry on the left. Each eye is imported with its own parameters.
// The default model's burst force reserve has no OpenSim counterpart: the export says so (per eye,
// in the warnings and in the file) and writes F_max with activations up to 1.
TEST(OsimExport, BurstReserveIsDroppedWithAWarning) {
  OculomotorModel m = test::default_model();
  m.right.tissue.law = m.left.tissue.law = TissueLaw::FickCoordinates;
  const OsimExport e = export_osim_model(m);
  ASSERT_EQ(e.warnings.size(), 2u);
  for (const std::string& w : e.warnings) EXPECT_NE(w.find("burst force reserve"), std::string::npos) << w;
  EXPECT_NE(e.xml.find("burst force reserve"), std::string::npos);
  const OsimImport back = parse_osim_model(e.xml, "exported.osim");
  for (Muscle mu : kAllMuscles) {
    EXPECT_EQ(back.model.right.muscles[mu].burst_reserve, 1.0);
    EXPECT_NEAR(back.model.right.muscles[mu].max_isometric_force, m.right.muscles[mu].max_isometric_force,
                1e-12 * m.right.muscles[mu].max_isometric_force);
  }
}

TEST(OsimExport, EditedEyesThatDifferRoundTripExactly) {
  OculomotorModel m = with_fick_tissue(test::default_model());
  m.right.muscles[Muscle::LR].activation_cap = 0.4;
  m.right.muscles[Muscle::IR].passive_force_scale = 5;
  m.right.muscles[Muscle::SR].active_force_scale = 0.5;
  m.right.muscles[Muscle::SR].passive_force_scale = 0.8;
  m.left.muscles[Muscle::MR].p_OPul += Vec3(0, 0, 1e-3);
  m.left.muscles[Muscle::SO].max_isometric_force *= 1.3;
  m.left.tissue.k_linear *= 1.2;
  const OsimExport e = export_osim_model(m);
  const OsimImport back = parse_osim_model(e.xml, "edited.osim");
  expect_same_eye(m.right, back.model.right);
  expect_same_eye(m.left, back.model.left);
  EXPECT_NE(back.model.left.muscles[Muscle::MR].p_OPul, back.model.right.muscles[Muscle::MR].p_OPul * -1);
  expect_same_behaviour(m, back.model);

  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(e.xml.c_str()));
  const auto passive = doc.select_nodes("//Millard2012EquilibriumMuscle[contains(@name, '_passive')]");
  ASSERT_EQ(passive.size(), 2u);  // r_Inferior_Rectus_passive, r_Superior_Rectus_passive
  const pugi::xml_node ir = doc.select_node("//Millard2012EquilibriumMuscle[@name='r_Inferior_Rectus_passive']").node();
  EXPECT_EQ(std::string(ir.child_value("max_control")), "0");
  EXPECT_DOUBLE_EQ(ir.child("max_isometric_force").text().as_double(), 4 * m.right.muscles[Muscle::IR].max_isometric_force);
}

// The XML parses and holds what an OpenSim user expects: two bodies and joints, 12 muscles,
// 6 tissue forces, wrap spheres of the globe radius, inertia 2/5·m·R², rigid tendons.
TEST(OsimExport, DocumentHasTheExpectedElements) {
  const OculomotorModel m = with_fick_tissue(test::default_model());
  const std::string xml = export_osim_model(m).xml;
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_string(xml.c_str());
  ASSERT_TRUE(ok) << ok.description();
  EXPECT_STREQ(doc.child("OpenSimDocument").attribute("Version").value(), "30516");
  EXPECT_EQ(doc.select_nodes("/OpenSimDocument/Model/BodySet/objects/Body").size(), 2u);
  EXPECT_EQ(doc.select_nodes("/OpenSimDocument/Model/JointSet/objects/CustomJoint").size(), 2u);
  EXPECT_EQ(doc.select_nodes("//CustomJoint/coordinates/Coordinate").size(), 6u);
  EXPECT_EQ(doc.select_nodes("/OpenSimDocument/Model/ForceSet/objects/Millard2012EquilibriumMuscle").size(), 12u);
  EXPECT_EQ(doc.select_nodes("/OpenSimDocument/Model/ForceSet/objects/ExpressionBasedCoordinateForce").size(), 6u);
  EXPECT_EQ(doc.select_nodes("//Millard2012EquilibriumMuscle/GeometryPath/PathPointSet/objects/PathPoint").size(), 36u);
  EXPECT_EQ(doc.select_nodes("//Millard2012EquilibriumMuscle[ignore_tendon_compliance='true']").size(), 12u);
  const auto spheres = doc.select_nodes("//Body/WrapObjectSet/objects/WrapSphere");
  ASSERT_EQ(spheres.size(), 2u);
  for (const auto& s : spheres) EXPECT_EQ(s.node().child("radius").text().as_double(), m.right.globe_radius);
  const pugi::xml_node r_eye = doc.select_node("//Body[@name='r_eye']").node();
  const double I = 0.4 * m.right.globe_mass * m.right.globe_radius * m.right.globe_radius;
  EXPECT_DOUBLE_EQ(std::stod(r_eye.child_value("inertia")), I);
  // UPAT's coordinate names, and its axes: head vertical (Y), interaural (Z), line of sight (X).
  const pugi::xml_node j = doc.select_node("//CustomJoint[@name='Right_Eye_Joint']").node();
  EXPECT_STREQ(j.select_node("SpatialTransform/TransformAxis[@name='rotation1']/coordinates").node().child_value(), "r_eye_add_abd");
  EXPECT_STREQ(j.select_node("SpatialTransform/TransformAxis[@name='rotation1']/axis").node().child_value(), "0 1 0");
  EXPECT_STREQ(j.select_node("SpatialTransform/TransformAxis[@name='rotation2']/axis").node().child_value(), "0 0 1");
  EXPECT_STREQ(j.select_node("SpatialTransform/TransformAxis[@name='rotation3']/axis").node().child_value(), "1 0 0");
}

// eyesim's own tissue law has no exact stock OpenSim force: exported as the per-coordinate law
// with a warning per eye and the same text as a comment in the file; it imports as that law.
TEST(OsimExport, RotationAxisTissueIsAnnouncedNotSilent) {
  const OculomotorModel& m = test::default_model();
  ASSERT_EQ(m.right.tissue.law, TissueLaw::RotationAxis);
  const OsimExport e = export_osim_model(m);
  ASSERT_EQ(e.warnings.size(), 4u);  // the tissue law and the burst reserve, per eye
  EXPECT_EQ(e.warnings[0].rfind("right eye: eyesim's rotation-axis tissue law", 0), 0u) << e.warnings[0];
  EXPECT_NE(e.warnings[0].find("first order"), std::string::npos);
  EXPECT_NE(e.xml.find("<!-- right eye: eyesim's rotation-axis tissue law"), std::string::npos);
  const OsimImport back = parse_osim_model(e.xml, "x.osim");
  EXPECT_EQ(back.model.right.tissue.law, TissueLaw::FickCoordinates);
  EXPECT_EQ(back.model.right.tissue.k_cubic, m.right.tissue.k_cubic);
  // Exact for a rotation about one axis from primary: a pure horizontal innervation lands alike.
  const MuscleActivations horizontal{{0.5, 0.1, 0.2, 0.2, 0.2, 0.2}};
  const auto x = solve_equilibrium(m.right, horizontal), y = solve_equilibrium(back.model.right, horizontal);
  EXPECT_NEAR(x.pose.h, y.pose.h, deg(0.2));
}

// What OpenSim cannot represent is refused naming the eye, muscle and field; nothing is guessed.
TEST(OsimExport, UnrepresentableFieldsAreNamedErrors) {
  auto error_of = [](const OculomotorModel& m) {
    try {
      export_osim_model(m);
    } catch (const InputError& e) {
      return e.where() + " | " + e.reason();
    }
    return std::string("no error");
  };
  OculomotorModel m = test::default_model();
  m.left.muscles[Muscle::SO].passive_force_scale = 0.5;  // weaker passive than active
  EXPECT_EQ(error_of(m).rfind("left/SO/passive_force_scale | (0.5) is below active_force_scale (1)", 0), 0u) << error_of(m);
  m = test::default_model();
  m.right.muscles[Muscle::MR].active_force_scale = 0;
  EXPECT_EQ(error_of(m).rfind("right/MR/active_force_scale | is 0", 0), 0u) << error_of(m);
  m = test::default_model();
  m.right.muscles[Muscle::IO].rigid_tendon = false;
  EXPECT_EQ(error_of(m).rfind("right/IO/rigid_tendon | is false", 0), 0u) << error_of(m);
}

// An unwritable destination fails with WriteError and leaves nothing behind.
TEST(OsimExport, UnwritablePathFailsCleanly) {
  const std::string dir = ::testing::TempDir() + "/eyesim_no_such_dir_osim";
  std::filesystem::remove_all(dir);
  EXPECT_THROW(write_osim_file(test::default_model(), dir + "/model.osim"), WriteError);
  EXPECT_FALSE(std::filesystem::exists(dir));
  const std::string ok = ::testing::TempDir() + "/eyesim_export_ok.osim";
  const auto warnings = write_osim_file(with_fick_tissue(test::default_model()), ok);
  EXPECT_TRUE(warnings.empty());
  EXPECT_NO_THROW(import_osim_file(ok));
  std::filesystem::remove(ok);
}

}  // namespace
}  // namespace eyesim
