// Import of OpenSim eye models (engine/src/interop/osim_import.cpp), checked on the UPAT model files
// (reference/upat/): the numbers OpenSim would simulate reach our model unchanged, the frame is
// mapped in one place, and what we cannot represent is refused with the XML element named.
#include "eyesim/engine/osim_import.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/orbital_tissue.hpp"

namespace eyesim {
namespace {

const std::string kUpatDir = std::string(EYESIM_SOURCE_DIR) + "/data/upat/";
const std::string kV1 = kUpatDir + "UPAT_Eye_Model_Passive_Pulleys_v1.osim";
const std::string kV4 = kUpatDir + "UPAT_Eye_Model_Passive_Pulleys_v4.osim";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the only occurrence of `from` (the test fails if there is not exactly one).
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error of importing `xml`: "<where> | <reason>".
std::string import_error(const std::string& xml) {
  try {
    parse_osim_model(xml, "test.osim");
  } catch (const InputError& e) {
    return e.where() + " | " + e.reason();
  }
  return "no error";
}

// OpenSim's X forward, Y up, Z right become eyesim's y, z, x: a rotation (det +1), so a
// right-eye insertion in front of and to the right of the centre is anterior and temporal.
TEST(OsimFrame, GroundAxesMapOntoHeadAxesByOneRotation) {
  EXPECT_EQ(osim_to_eyesim_axes(Vec3::UnitX()), Vec3::UnitY());  // anterior
  EXPECT_EQ(osim_to_eyesim_axes(Vec3::UnitY()), Vec3::UnitZ());  // superior
  EXPECT_EQ(osim_to_eyesim_axes(Vec3::UnitZ()), Vec3::UnitX());  // subject's right
  Mat3 M;
  for (int k = 0; k < 3; ++k) M.col(k) = osim_to_eyesim_axes(Vec3::Unit(k));
  EXPECT_EQ(M.determinant(), 1.0);
  const Vec3 p_G(0.0065, 0, 0.0101);  // UPAT LR insertion
  EXPECT_EQ(eyesim_to_osim_axes(osim_to_eyesim_axes(p_G)), p_G);
  EXPECT_EQ(osim_to_eyesim_axes(p_G), Vec3(0.0101, 0.0065, 0));
}

// v4 and v1 both load; the right eye carries the muscles, the eyes are 62 mm apart, the globe is
// UPAT's 7.5 g, 12 mm sphere, activation 5 ms / 5 ms, and the joints are Fick-ordered with
// inc_exc counted as excyclotorsion (so t = -inc_exc on the right eye, +inc_exc on the left).
TEST(OsimImport, LoadsUpatV4AndV1) {
  for (const std::string& path : {kV4, kV1}) {
    SCOPED_TRACE(path);
    const OsimImport imp = import_osim_file(path);
    EXPECT_EQ(imp.muscled_side, Side::Right);
    EXPECT_EQ(imp.model.source, path);
    EXPECT_NEAR(imp.model.interpupillary_distance, 0.062, 1e-15);
    for (Side s : {Side::Right, Side::Left}) {
      EXPECT_EQ(imp.model.eye(s).globe_radius, 0.012);
      EXPECT_EQ(imp.model.eye(s).globe_mass, 0.0075);
    }
    EXPECT_EQ(imp.model.right.activation_time_constant, 0.005);
    EXPECT_EQ(imp.model.right.deactivation_time_constant, 0.005);
    EXPECT_EQ(imp.muscle_names[Muscle::LR], "r_Lateral_Rectus");
    EXPECT_EQ(imp.muscle_names[Muscle::IO], "r_Inferior_Oblique");
    ASSERT_EQ(imp.coordinates.size(), 2u);
    EXPECT_EQ(imp.coordinates[0].side, Side::Right);
    EXPECT_EQ(imp.coordinates[0].names, (std::array<std::string, 3>{"r_eye_add_abd", "r_eye_sup_inf", "r_eye_inc_exc"}));
    EXPECT_EQ(imp.coordinates[0].scale, (std::array<double, 3>{1, 1, -1}));
    EXPECT_EQ(imp.coordinates[1].side, Side::Left);
    EXPECT_EQ(imp.coordinates[1].scale, (std::array<double, 3>{-1, 1, 1}));
  }
  EXPECT_EQ(import_osim_file(kV4).model.name, "UPAT_Eye_Model_Passive_Pulleys_v4");
}

// Each muscle's numbers are the XML's, bit for bit (UPAT v4; reference/model-physics.md §1.3),
// with UPAT's curve overrides, OpenSim's empty-means-default passive curve rule, a rigid tendon,
// and no length offset (OpenSim reads its curves at the plain fibre length).
TEST(OsimImport, MuscleParametersAreTheXmlValues) {
  const OsimImport imp = import_osim_file(kV4);
  struct Row {
    Muscle m;
    double f_max, l_opt, l_ts, v_max;
  };
  const Row rows[] = {{Muscle::LR, 1.4710000000000001, 0.048980000000000003, 0.0083999999999999995, 3.8483999999999998},
                      {Muscle::MR, 1.5740000000000001, 0.040840000000000001, 0.0038, 4.6154999999999999},
                      {Muscle::SR, 1.1768000000000001, 0.04487, 0.0054000000000000003, 4.2008999999999999},
                      {Muscle::IR, 1.4269000000000001, 0.045490000000000003, 0.0047999999999999996, 4.1436999999999999},
                      {Muscle::SO, 0.60309999999999997, 0.039559999999999998, 0.026499999999999999, 4.7648000000000001},
                      {Muscle::IO, 0.55900000000000005, 0.041099999999999998, 0.0015, 4.5862999999999996}};
  for (const Row& r : rows) {
    SCOPED_TRACE(std::string(muscle_name(r.m)));
    const MuscleParameters& p = imp.model.right.muscle(r.m);
    EXPECT_EQ(p.max_isometric_force, r.f_max);
    EXPECT_EQ(p.optimal_fiber_length, r.l_opt);
    EXPECT_EQ(p.tendon_slack_length, r.l_ts);
    EXPECT_EQ(p.max_contraction_velocity, r.v_max);
    EXPECT_EQ(p.activation_cap, 1.0);
    EXPECT_EQ(p.curve_length_offset, 0.0);
    EXPECT_TRUE(p.rigid_tendon);
    EXPECT_EQ(p.active_force_length, (ActiveForceLengthParams{0.55, 0.7, 1.8, 2.4, 0}));
    EXPECT_EQ(p.passive_force_length, (PassiveForceLengthParams{-0.18, 0.4, 0, 0, -1}));
    EXPECT_EQ(p.force_velocity, ForceVelocityParams{});
    EXPECT_EQ(p.tendon_force_length.strain_at_one_norm_force, 1.0);
    EXPECT_EQ(p.tendon_force_length.stiffness_at_one_norm_force, 0.0);  // default rule 1.375/e_iso
  }
}

// Path points: origin and pulley (ground) and insertion (eye body) pass through the one frame
// function unchanged otherwise (the right eye's centre is the ground origin); the left eye's are
// their mirror images.
TEST(OsimImport, PathPointsGoThroughTheFrameFunction) {
  const OsimImport imp = import_osim_file(kV4);
  struct Row {
    Muscle m;
    Vec3 ori_G, pul_G, ins_B;
  };
  const Row rows[] = {
      {Muscle::LR, {-0.034, 0.0006, -0.013}, {-0.0102, 0.0003, 0.012}, {0.0065, 0, 0.0101}},
      {Muscle::MR, {-0.030, 0.0006, -0.017}, {-0.0053, 0.00014, -0.0146}, {0.0088, 0, -0.0096}},
      {Muscle::SR, {-0.0317, 0.0036, -0.016}, {-0.0092, 0.012, -0.002}, {0.0076, 0.0104, 0}},
      {Muscle::IR, {-0.0317, -0.0024, -0.016}, {-0.0042, -0.0128, -0.0042}, {0.00805, -0.0102, 0}},
      {Muscle::SO, {-0.0308342, 0.00114521, -0.0164402}, {0.0082, 0.0122, -0.0152}, {-0.0044, 0.011, 0.0029}},
      {Muscle::IO, {0.0113, -0.0154, -0.0111}, {-0.00718, -0.0135, 0}, {-0.008, 0, 0.009}}};
  for (const Row& r : rows) {
    SCOPED_TRACE(std::string(muscle_name(r.m)));
    const MuscleParameters& p = imp.model.right.muscle(r.m);
    EXPECT_EQ(p.p_OOri, osim_to_eyesim_axes(r.ori_G));
    EXPECT_EQ(p.p_OPul, osim_to_eyesim_axes(r.pul_G));
    EXPECT_EQ(p.p_EIns, osim_to_eyesim_axes(r.ins_B));
    EXPECT_EQ(imp.model.left.muscle(r.m).p_EIns, mirror_to_left(p.p_EIns));
  }
  // Anatomy as a check on the mapping: LR inserts temporally, MR nasally, SR above, IR below.
  EXPECT_GT(imp.model.right.muscle(Muscle::LR).p_EIns.x(), 0);
  EXPECT_LT(imp.model.right.muscle(Muscle::MR).p_EIns.x(), 0);
  EXPECT_GT(imp.model.right.muscle(Muscle::SR).p_EIns.z(), 0);
  EXPECT_LT(imp.model.right.muscle(Muscle::IR).p_EIns.z(), 0);
}

// Tissue: v1's SpringGeneralizedForce (linear, no viscosity) and v4's polynomial expression
// -0.002225*q-34.5297*0.0001*q^3-1*0.002*qdot become k_linear, k_cubic, viscosity of the
// per-Fick-coordinate law.
TEST(OsimImport, TissueForcesBecomeTheFickCoordinateLaw) {
  constexpr double kRounding = 1e-18;  // N·m/rad; products of decimal literals
  const OrbitalTissueParameters v4 = import_osim_file(kV4).model.right.tissue;
  EXPECT_EQ(v4.law, TissueLaw::FickCoordinates);
  EXPECT_NEAR(v4.k_linear, 0.002225, kRounding);
  EXPECT_NEAR(v4.k_cubic, 34.5297 * 0.0001, kRounding);
  EXPECT_NEAR(v4.viscosity, 0.002, kRounding);
  const OrbitalTissueParameters v1 = import_osim_file(kV1).model.right.tissue;
  EXPECT_EQ(v1.k_linear, 0.002225);
  EXPECT_EQ(v1.k_cubic, 0.0);
  EXPECT_EQ(v1.viscosity, 0.0);
  EXPECT_EQ(import_osim_file(kV4).model.left.tissue.k_linear, v4.k_linear);  // the mirror eye's
}

// The file applies -k·q - k3·q^3 - c·qdot to each Fick coordinate, and so does the imported model:
// at UPAT's oblique final pose (14.9, -14.9 deg) the generalized forces equal the file's
// expression per coordinate, with no cross-talk into torsion; the torque is J^-T of them (its
// power against any angular velocity equals Q·qdot); the damping likewise. The isotropic law
// (seed eq. 3) would give 8.8 % more in h and v there and a torsional part.
TEST(OsimImport, TissueLawIsTheFilesPerCoordinateLaw) {
  const EyeModel& eye = import_osim_file(kV4).model.right;
  const OrbitalTissueParameters& k = eye.tissue;
  auto file_force = [&](double q) { return -k.k_linear * q - k.k_cubic * q * q * q; };
  constexpr double kForceTolerance = 1e-15;  // N·m, rounding of ~1e-4 N·m forces
  const FickAngles q{0.26037779, -0.26047792, -0.00100633};
  const OrbitalTissueLoad load = compute_orbital_tissue(eye, q);
  EXPECT_NEAR(-load.dU_dq[0], file_force(q.h), kForceTolerance);
  EXPECT_NEAR(-load.dU_dq[1], file_force(q.v), kForceTolerance);
  EXPECT_NEAR(-load.dU_dq[2], file_force(q.t), kForceTolerance);
  const Mat3 J = compute_angular_velocity_jacobian(eye.side, q);
  const Vec3 qdot(0.3, -0.7, 0.2), w = J * qdot;
  EXPECT_NEAR(load.torque_O.dot(w), -load.dU_dq.dot(qdot), 1e-17);
  EXPECT_NEAR(compute_tissue_damping_torque(eye, q, w).dot(w), -k.viscosity * qdot.squaredNorm(), 1e-17);
  EyeModel isotropic = eye;
  isotropic.tissue.law = TissueLaw::RotationAxis;
  const OrbitalTissueLoad iso = compute_orbital_tissue(isotropic, q);
  EXPECT_NEAR(iso.dU_dq[0] / load.dU_dq[0], 1.088, 0.001);
  EXPECT_GT(std::abs(iso.dU_dq[2]), 5e-5);
}

// v4's left eye follows the right by three CoordinateCouplerConstraints l_q = r_q. In anatomical
// angles that is conjugate version: h_L = -h_R (both look the same way), v_L = v_R, t_L = -t_R.
TEST(OsimImport, CouplingsAreReportedInAnatomicalAngles) {
  const OsimImport imp = import_osim_file(kV4);
  ASSERT_EQ(imp.couplings.size(), 3u);
  const double expected_ratio[3] = {-1, 1, -1};
  for (const OsimCoupling& c : imp.couplings) {
    EXPECT_EQ(c.dependent_side, Side::Left);
    EXPECT_EQ(c.independent_side, Side::Right);
    EXPECT_EQ(c.dependent, c.independent);
    EXPECT_EQ(c.ratio, expected_ratio[c.dependent]) << c.element;
  }
  EXPECT_TRUE(import_osim_file(kV1).couplings.empty());
}

// v4 carries the authors' FixationController: reported by element, skipped. v1 has an empty
// ControllerSet and locked left-eye coordinates, which are reported instead.
TEST(OsimImport, ControllerSetIsReportedAndSkipped) {
  const OsimImport v4 = import_osim_file(kV4);
  ASSERT_EQ(v4.warnings.size(), 1u);
  EXPECT_EQ(v4.warnings[0].rfind("OpenSimDocument/Model/ControllerSet/objects/FixationController[name=fixation_controller]: "
                                 "controller skipped",
                                 0),
            0u)
      << v4.warnings[0];
  bool in_notes = false;
  for (const auto& n : v4.model.notes) in_notes |= n.find("FixationController") != std::string::npos;
  EXPECT_TRUE(in_notes);
  const OsimImport v1 = import_osim_file(kV1);
  ASSERT_EQ(v1.warnings.size(), 3u);
  for (const auto& w : v1.warnings) EXPECT_NE(w.find("locked coordinate of the eye without muscles"), std::string::npos) << w;
}

// Muscles of one eye only; the other eye is the mirror image. Moving UPAT's muscle-less eye to
// the other side (offset +62 mm instead of -62 mm) makes the muscled eye a left eye: its file
// points are then its own O/E coordinates (head axes), and the canonical right eye is their mirror.
TEST(OsimImport, MuscledLeftEyeIsMirroredIntoTheCanonicalRightEye) {
  const std::string xml = replace_once(slurp(kV4), "<translation>0 0 -0.062</translation>", "<translation>0 0 0.062</translation>");
  const OsimImport imp = parse_osim_model(xml, "left.osim");
  EXPECT_EQ(imp.muscled_side, Side::Left);
  EXPECT_NEAR(imp.model.interpupillary_distance, 0.062, 1e-15);
  const Vec3 ins_B(0.0065, 0, 0.0101);  // the file's r_Lateral_Rectus insertion
  EXPECT_EQ(imp.model.left.muscle(Muscle::LR).p_EIns, osim_to_eyesim_axes(ins_B));
  EXPECT_EQ(imp.model.right.muscle(Muscle::LR).p_EIns, mirror_to_left(osim_to_eyesim_axes(ins_B)));
  EXPECT_EQ(imp.coordinates[0].side, Side::Left);
  EXPECT_EQ(imp.coordinates[0].scale, (std::array<double, 3>{-1, 1, 1}));
  // Same geometry seen from either eye: equal path lengths at primary position.
  PerMuscle<MusclePath> right, left;
  compute_muscle_paths(imp.model.right, FickAngles{}, false, right);
  compute_muscle_paths(imp.model.left, FickAngles{}, false, left);
  for (Muscle m : kAllMuscles) EXPECT_NEAR(right[m].length, left[m].length, 1e-15) << muscle_name(m);
}

// OpenSim's all-or-none rule for the passive curve's optional properties.
TEST(OsimImport, PartlySetOptionalCurvePropertiesAreRefused) {
  std::string xml = slurp(kV4);
  const std::string empty = "<stiffness_at_low_force></stiffness_at_low_force>";
  xml.replace(xml.find(empty), empty.size(), "<stiffness_at_low_force>0.2</stiffness_at_low_force>");
  EXPECT_EQ(import_error(xml),
            "OpenSimDocument/Model/ForceSet/objects/Millard2012EquilibriumMuscle[name=r_Lateral_Rectus]/FiberForceLengthCurve | "
            "stiffness_at_low_force, stiffness_at_one_norm_force and curviness must be all set or all empty (OpenSim's rule)");
}

// A compliant tendon (ignore_tendon_compliance false) is eyesim's elastic tendon with the file's fibre
// damping; without damping it is refused (the equilibrium model needs it).
TEST(OsimImport, CompliantTendonsBecomeElasticTendons) {
  std::string v4 = slurp(kV4);
  for (std::size_t at; (at = v4.find("<ignore_tendon_compliance>true</ignore_tendon_compliance>")) != std::string::npos;)
    v4.replace(at, 57, "<ignore_tendon_compliance>false</ignore_tendon_compliance>");
  EXPECT_NE(import_error(v4).find("needs fiber_damping > 0"), std::string::npos) << import_error(v4);
  for (std::size_t at; (at = v4.find("<fiber_damping>0</fiber_damping>")) != std::string::npos;)
    v4.replace(at, 32, "<fiber_damping>0.1</fiber_damping>");
  const OsimImport imp = parse_osim_model(v4, "compliant.osim");
  for (Muscle m : kAllMuscles) {
    EXPECT_FALSE(imp.model.right.muscle(m).rigid_tendon) << muscle_name(m);
    EXPECT_EQ(imp.model.right.muscle(m).fiber_damping, 0.1) << muscle_name(m);
  }
}

// Anything physical we cannot represent names its element and says why.
TEST(OsimImport, UnsupportedElementsAreNamedErrors) {
  const std::string v4 = slurp(kV4);
  const std::string lr_open = "<Millard2012EquilibriumMuscle name=\"r_Lateral_Rectus\">";
  {
    std::string t = replace_once(v4, lr_open, "<Thelen2003Muscle name=\"r_Lateral_Rectus\">");
    // Close the renamed element: the first muscle's closing tag.
    t.replace(t.find("</Millard2012EquilibriumMuscle>"), 31, "</Thelen2003Muscle>");
    EXPECT_EQ(import_error(t),
              "OpenSimDocument/Model/ForceSet/objects/Thelen2003Muscle[name=r_Lateral_Rectus] | unsupported force type");
  }
  EXPECT_EQ(import_error(replace_once(v4, "<fiber_damping>0</fiber_damping>\n\t\t\t\t\t<!--Assumed initial activation level if none is assigned.-->\n\t\t\t\t\t<default_activation>0</default_activation>\n\t\t\t\t\t<!--Assumed initial fiber length if none is assigned.-->\n\t\t\t\t\t<default_fiber_length>0.051299999999999998",
                                      "<fiber_damping>0.1</fiber_damping><default_fiber_length>0.051299999999999998")),
            "OpenSimDocument/Model/ForceSet/objects/Millard2012EquilibriumMuscle[name=r_Lateral_Rectus]/fiber_damping | "
            "fibre damping with a rigid tendon (OpenSim's default 0.1 when absent) is not supported; set fiber_damping 0");
  EXPECT_EQ(import_error(replace_once(v4, "<expression>-0.002225*q-34.5297*0.0001*q^3-1*0.002*qdot</expression>\n\t\t\t\t</ExpressionBasedCoordinateForce>\n\t\t\t\t<ExpressionBasedCoordinateForce name=\"sup_inf_tissue\">",
                                      "<expression>-0.002225*q-0.001*q^2</expression>\n\t\t\t\t</ExpressionBasedCoordinateForce>\n\t\t\t\t<ExpressionBasedCoordinateForce name=\"sup_inf_tissue\">")),
            "OpenSimDocument/Model/ForceSet/objects/ExpressionBasedCoordinateForce[name=add_adb_tissue]/expression | "
            "term q^2*qdot^0 is not representable (eyesim's tissue is k·e + k3·e^3 + c·ė: q, q^3 and qdot only)");
  EXPECT_EQ(import_error(replace_once(v4, "<dimensions> 0.012 0.012 0.012</dimensions>\n\t\t\t\t\t\t\t</WrapEllipsoid>\n\t\t\t\t\t\t\t<WrapEllipsoid name=\"right_eye_wrap2\">",
                                      "<dimensions> 0.012 0.013 0.012</dimensions>\n\t\t\t\t\t\t\t</WrapEllipsoid>\n\t\t\t\t\t\t\t<WrapEllipsoid name=\"right_eye_wrap2\">")),
            "OpenSimDocument/Model/BodySet/objects/Body[name=r_eye]/WrapObjectSet/objects/WrapEllipsoid[name=right_eye_wrap] | "
            "ellipsoid with unequal semi-axes; eyesim wraps only over a sphere");
  // Helmholtz order (vertical first) is not Fick: refused at the first rotation.
  {
    std::string t = replace_once(v4, "<coordinates>r_eye_add_abd</coordinates>\n\t\t\t\t\t\t\t<!--Rotation or translation axis for the transform.-->\n\t\t\t\t\t\t\t<axis>0 1 0</axis>",
                                 "<coordinates>r_eye_add_abd</coordinates>\n\t\t\t\t\t\t\t<axis>0 0 1</axis>");
    t = replace_once(t, "<coordinates>r_eye_sup_inf</coordinates>\n\t\t\t\t\t\t\t<!--Rotation or translation axis for the transform.-->\n\t\t\t\t\t\t\t<axis>0 0 1</axis>",
                     "<coordinates>r_eye_sup_inf</coordinates>\n\t\t\t\t\t\t\t<axis>0 1 0</axis>");
    EXPECT_NE(import_error(t).find("TransformAxis[name=rotation1] | rotation 1 must be about the head-vertical axis"),
              std::string::npos)
        << import_error(t);
  }
  EXPECT_EQ(import_error("<OpenSimDocument><Model name=\"x\"><BodySet>"), "test.osim:1 | not valid XML: Start-end tags mismatch");
}


// The importer ends at the model's one gate (finalize_eye_model): a tendon longer than the whole
// muscle path leaves the fibre no length, and is refused at the muscle's node. Before the gate the
// file imported and every solver read the force–length curves at a negative fibre length.
TEST(OsimImport, ModelInvariantsAreCheckedAtTheGate) {
  const std::string v4 = slurp(kV4);
  const std::string e = import_error(replace_once(v4, "<tendon_slack_length>0.0083999999999999995</tendon_slack_length>",
                                                  "<tendon_slack_length>0.09</tendon_slack_length>"));
  EXPECT_NE(e.find("r_Lateral_Rectus"), std::string::npos) << e;
  EXPECT_NE(e.find("longer than the whole muscle path"), std::string::npos) << e;
}

}  // namespace
}  // namespace eyesim
