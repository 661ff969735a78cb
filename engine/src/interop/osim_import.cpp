#include "eyesim/engine/osim_import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "eyesim/engine/finalize.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/units.hpp"
#include "osim_expression.hpp"
#include "osim_xml.hpp"

namespace eyesim {

Vec3 osim_to_eyesim_axes(const Vec3& v_G) { return {v_G.z(), v_G.x(), v_G.y()}; }
Vec3 eyesim_to_osim_axes(const Vec3& v_H) { return {v_H.y(), v_H.z(), v_H.x()}; }

namespace {

using namespace osim;  // the XML toolkit and the expression parser (osim_xml.hpp, osim_expression.hpp)

// Axis directions, zero offsets and equal coefficients are compared to this relative precision:
// the files print 17 significant digits, so anything larger is a real difference.
constexpr double kExactTolerance = 1e-9;

bool is_zero(const Vec3& v) { return v.norm() <= kExactTolerance; }

// ---- Functions (TransformAxis, CoordinateCouplerConstraint) ----------------------------------

struct Linear {
  double slope = 0, intercept = 0;
  bool constant = false;  // a Constant function: slope 0
};

// A LinearFunction or a Constant, directly (OpenSim 4: <LinearFunction name="function">) or
// wrapped (OpenSim 3: <function><LinearFunction>). Anything else cannot be represented.
Linear read_function(Node holder, const char* wrapper) {
  Node f;
  if (Node w = holder.child(wrapper)) {
    for (Node c : w.children())
      if (c.type() == pugi::node_element) f = c;
    if (!f) fail(w, "no function given");
  } else {
    for (Node c : holder.children())
      if (c.type() == pugi::node_element && c.attribute("name").as_string() == std::string(wrapper)) f = c;
  }
  if (!f) fail(holder, std::string("no <") + wrapper + "> function");
  const std::string kind = f.name();
  if (kind == "LinearFunction") {
    const auto c = numbers_of(f.child("coefficients"));
    if (c.size() != 2) fail(f, "LinearFunction needs two coefficients (slope, intercept)");
    return {c[0], c[1], false};
  }
  if (kind == "Constant") return {0, number_or(f, "value", 0), true};
  fail(f, "unsupported function type (only LinearFunction and Constant are)");
}

// ---- Model pieces ----------------------------------------------------------------------------

struct Body {
  std::string name;
  Node node;
  double mass = 0;
  Vec3 mass_center = Vec3::Zero();
  std::array<double, 6> inertia{};  // Ixx Iyy Izz Ixy Ixz Iyz
  struct Wrap {
    Node node;
    double radius = 0;
  };
  std::map<std::string, Wrap> wraps;
};

struct Coordinate {
  std::string name;
  Node node;
  bool locked = false, clamped = false, prescribed = false;
  double default_value = 0;
};

struct Joint {
  std::string name, child_body;
  Node node;
  Vec3 p_GCentre = Vec3::Zero();  // joint centre in ground [m], G axes
  std::vector<Coordinate> coordinates;
  struct Rotation {
    std::string coordinate;
    Vec3 axis_G;
    double slope = 1;
    Node node;
  };
  std::vector<Rotation> rotations;  // in SpatialTransform order
};

struct TissueCoefficients {
  double linear = 0, cubic = 0, viscous = 0;  // τ = −linear·q − cubic·q³ − viscous·q̇ (file coordinate)
  std::vector<Node> sources;
};

Body read_body(Node b) {
  allow_only(b, {"mass", "mass_center", "inertia", "inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy",
                 "inertia_xz", "inertia_yz", "WrapObjectSet", "Joint", "components"});
  Body body;
  body.name = b.attribute("name").as_string();
  body.node = b;
  body.mass = number_or(b, "mass", 0);
  if (Node mc = b.child("mass_center")) body.mass_center = vec3_of(mc);
  if (Node in = b.child("inertia")) {
    const auto v = numbers_of(in);
    if (v.size() != 6) fail(in, "expected six numbers Ixx Iyy Izz Ixy Ixz Iyz");
    std::copy(v.begin(), v.end(), body.inertia.begin());
  } else {
    const char* tags[6] = {"inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy", "inertia_xz", "inertia_yz"};
    for (int k = 0; k < 6; ++k) body.inertia[k] = number_or(b, tags[k], 0);
  }
  if (Node comps = b.child("components"))
    for (Node c : comps.children())
      if (c.type() == pugi::node_element) fail(c, "unsupported component on a body");
  if (Node set = b.child("WrapObjectSet")) {
    for (Node w : set.child("objects").children()) {
      if (w.type() != pugi::node_element) continue;
      const std::string kind = w.name();
      Body::Wrap wrap{w, 0};
      allow_only(w, {"active", "xyz_body_rotation", "translation", "quadrant", "dimensions", "radius"});
      if (kind == "WrapSphere") {
        wrap.radius = number_of(w.child("radius"));
      } else if (kind == "WrapEllipsoid") {
        const Vec3 d = vec3_of(w.child("dimensions"));
        if (std::abs(d.x() - d.y()) > kExactTolerance * d.x() || std::abs(d.x() - d.z()) > kExactTolerance * d.x())
          fail(w, "ellipsoid with unequal semi-axes; eyesim wraps only over a sphere");
        wrap.radius = d.x();  // a sphere: its rotation (xyz_body_rotation) does not matter
      } else {
        fail(w, "unsupported wrap object type (WrapSphere and spherical WrapEllipsoid are supported)");
      }
      if (!(wrap.radius > 0)) fail(w, "radius must be > 0");
      if (Node t = w.child("translation"); t && !is_zero(vec3_of(t)))
        fail(t, "wrap sphere not centred on the body origin; eyesim wraps over the globe centred at the eye's centre");
      if (!bool_or(w, "active", true)) fail(w, "inactive wrap object; eyesim always wraps muscles over the globe");
      if (Node q = w.child("quadrant"); q && !text_of(q).empty() && text_of(q) != "all")
        fail(q, "one-sided wrapping (quadrant \"" + text_of(q) + "\") is not supported");
      body.wraps[w.attribute("name").as_string()] = wrap;
    }
  }
  return body;
}

// CustomJoint of OpenSim 4 (sockets, frames) or OpenSim 3 (nested in its child Body).
Joint read_custom_joint(Node j, const std::string& child_body_v3) {
  Joint joint;
  joint.name = j.attribute("name").as_string();
  joint.node = j;
  Vec3 p_parent = Vec3::Zero(), r_parent = Vec3::Zero(), p_child = Vec3::Zero(), r_child = Vec3::Zero();
  std::string parent;
  if (!child_body_v3.empty()) {  // OpenSim 3
    allow_only(j, {"parent_body", "location_in_parent", "orientation_in_parent", "location", "orientation",
                   "CoordinateSet", "reverse", "SpatialTransform"});
    parent = text_of(j.child("parent_body"));
    joint.child_body = child_body_v3;
    if (Node n = j.child("location_in_parent")) p_parent = vec3_of(n);
    if (Node n = j.child("orientation_in_parent")) r_parent = vec3_of(n);
    if (Node n = j.child("location")) p_child = vec3_of(n);
    if (Node n = j.child("orientation")) r_child = vec3_of(n);
    if (bool_or(j, "reverse", false)) fail(j.child("reverse"), "reversed joints are not supported");
  } else {  // OpenSim 4
    allow_only(j, {"socket_parent_frame_connectee_name", "socket_child_frame_connectee_name", "coordinates",
                   "frames", "SpatialTransform"});
    std::map<std::string, Node> frames;
    for (Node f : j.child("frames").children("PhysicalOffsetFrame")) frames[f.attribute("name").as_string()] = f;
    for (Node f : j.child("frames").children())
      if (f.type() == pugi::node_element && std::string(f.name()) != "PhysicalOffsetFrame")
        fail(f, "unsupported joint frame type");
    auto resolve = [&](const char* socket, Vec3& p, Vec3& r) {
      const Node s = j.child(socket);
      if (!s) fail(j, std::string("missing <") + socket + ">");
      std::string name = last_component(text_of(s));
      if (auto it = frames.find(name); it != frames.end()) {
        allow_only(it->second, {"socket_parent_connectee_name", "translation", "orientation"});
        p = vec3_of(it->second.child("translation"));
        r = vec3_of(it->second.child("orientation"));
        name = last_component(text_of(it->second.child("socket_parent_connectee_name")));
      }
      return name;
    };
    parent = resolve("socket_parent_frame_connectee_name", p_parent, r_parent);
    joint.child_body = resolve("socket_child_frame_connectee_name", p_child, r_child);
  }
  if (parent != "ground") fail(j, "parent \"" + parent + "\" is not ground; eyesim's eyes are jointed to the head");
  if (!is_zero(r_parent) || !is_zero(r_child))
    fail(j, "rotated joint frames are not supported (orientation offsets must be 0)");
  if (!is_zero(p_child)) fail(j, "the joint centre must be the child body's origin (child offset 0)");
  joint.p_GCentre = p_parent;

  Node coords = child_body_v3.empty() ? j.child("coordinates") : j.child("CoordinateSet").child("objects");
  for (Node c : coords.children("Coordinate")) {
    allow_only(c, {"motion_type", "default_value", "default_speed_value", "range", "clamped", "locked",
                   "prescribed_function", "prescribed", "is_free_to_satisfy_constraints"});
    if (Node mt = c.child("motion_type"); mt && text_of(mt) != "rotational") fail(mt, "only rotational coordinates");
    Coordinate co{c.attribute("name").as_string(), c, bool_or(c, "locked", false), bool_or(c, "clamped", false),
                  bool_or(c, "prescribed", false), number_or(c, "default_value", 0)};
    joint.coordinates.push_back(co);
  }
  const Node st = j.child("SpatialTransform");
  if (!st) fail(j, "CustomJoint without SpatialTransform");
  for (Node ta : st.children("TransformAxis")) {
    allow_only(ta, {"coordinates", "axis", "function", "LinearFunction", "Constant"});
    const std::string axis_name = ta.attribute("name").as_string();
    std::istringstream names(text_of(ta.child("coordinates")));
    std::vector<std::string> cs;
    for (std::string s; names >> s;) cs.push_back(s);
    const Linear f = read_function(ta, "function");
    if (axis_name.rfind("translation", 0) == 0) {
      if (!(f.slope == 0 && f.intercept == 0) || (!cs.empty() && !f.constant))
        fail(ta, "translating eye joints are not supported (translations must be Constant 0)");
      continue;
    }
    if (cs.empty()) {
      if (f.intercept != 0) fail(ta, "a fixed rotation offset is not supported");
      continue;
    }
    if (cs.size() != 1) fail(ta, "a rotation driven by several coordinates is not supported");
    if (f.constant || f.intercept != 0 || f.slope == 0)
      fail(ta, "rotation function must be linear through 0 (LinearFunction with intercept 0)");
    const Vec3 axis = vec3_of(ta.child("axis"));
    if (!(axis.norm() > 0)) fail(ta.child("axis"), "zero axis");
    joint.rotations.push_back({cs[0], axis.normalized(), f.slope, ta});
  }
  return joint;
}

// Fick order check and the coordinate -> anatomical angle map of one eye (frames.hpp):
// right eye R_OE = Rz(h)·Rx(v)·Ry(−t), left eye R_OE = Rz(−h)·Rx(v)·Ry(t), both in that eye's O.
OsimCoordinateMap fick_map(const Joint& joint, Side side) {
  if (joint.rotations.size() != 3)
    fail(joint.node, "expected three rotational coordinates, found " + std::to_string(joint.rotations.size()));
  const Vec3 expected[3] = {Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY()};
  const char* role[3] = {"the head-vertical axis (horizontal, first)", "the interaural axis (vertical, second)",
                         "the line of sight (torsion, last)"};
  OsimCoordinateMap map;
  map.side = side;
  map.joint = joint.name;
  for (int k = 0; k < 3; ++k) {
    const auto& r = joint.rotations[k];
    const Vec3 u = osim_to_eyesim_axes(r.axis_G);
    const double c = u.dot(expected[k]);
    if (std::abs(std::abs(c) - 1) > kExactTolerance)
      fail(r.node, std::string("rotation ") + std::to_string(k + 1) + " must be about " + role[k] +
                       ": eyesim reads only Fick-ordered eye joints (horizontal, vertical, torsion)");
    const double s = (c > 0 ? 1.0 : -1.0) * r.slope;
    // Right: h = s0·q0, v = s1·q1, t = −s2·q2. Left: h = −s0·q0, v = s1·q1, t = s2·q2.
    const double sign[3] = {side == Side::Right ? 1.0 : -1.0, 1.0, side == Side::Right ? -1.0 : 1.0};
    map.names[k] = r.coordinate;
    map.scale[k] = sign[k] * s;
    for (int i = 0; i < k; ++i)
      if (map.names[i] == r.coordinate) fail(r.node, "coordinate \"" + r.coordinate + "\" drives two rotations");
  }
  return map;
}

// `passive` (may be null): set when the name ends in "passive" (eyesim's export writes
// "<muscle>_passive" for the passive part of a muscle with passive_force_scale > active_force_scale).
std::optional<Muscle> muscle_from_osim_name(const std::string& name, bool* passive = nullptr) {
  std::string key;
  std::string token;
  auto flush = [&] {
    if (token != "r" && token != "l" && token != "right" && token != "left") key += token;
    token.clear();
  };
  for (char ch : name) {
    if (std::isalnum(static_cast<unsigned char>(ch))) token += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    else flush();
  }
  flush();
  static const std::map<std::string, Muscle> kNames = {
      {"lr", Muscle::LR}, {"lateralrectus", Muscle::LR}, {"rectuslateralis", Muscle::LR},
      {"mr", Muscle::MR}, {"medialrectus", Muscle::MR}, {"rectusmedialis", Muscle::MR},
      {"sr", Muscle::SR}, {"superiorrectus", Muscle::SR}, {"rectussuperior", Muscle::SR},
      {"ir", Muscle::IR}, {"inferiorrectus", Muscle::IR}, {"rectusinferior", Muscle::IR},
      {"so", Muscle::SO}, {"superioroblique", Muscle::SO}, {"obliquussuperior", Muscle::SO},
      {"io", Muscle::IO}, {"inferioroblique", Muscle::IO}, {"obliquusinferior", Muscle::IO}};
  if (auto it = kNames.find(key); it != kNames.end()) return it->second;
  constexpr std::string_view kPassive = "passive";
  if (passive && key.size() > kPassive.size() && key.compare(key.size() - kPassive.size(), kPassive.size(), kPassive) == 0)
    if (auto it = kNames.find(key.substr(0, key.size() - kPassive.size())); it != kNames.end()) {
      *passive = true;
      return it->second;
    }
  return std::nullopt;
}

// Curves: absent properties take OpenSim's defaults (our parameter structs' defaults); the
// optional ones follow OpenSim's all-or-none rule when empty.
void read_curves(Node m, MuscleParameters& p) {
  if (Node c = m.child("ActiveForceLengthCurve")) {
    allow_only(c, {"min_norm_active_fiber_length", "transition_norm_fiber_length", "max_norm_active_fiber_length",
                   "shallow_ascending_slope", "minimum_value"});
    auto& a = p.active_force_length;
    a.min_norm_active_fiber_length = number_or(c, "min_norm_active_fiber_length", a.min_norm_active_fiber_length);
    a.transition_norm_fiber_length = number_or(c, "transition_norm_fiber_length", a.transition_norm_fiber_length);
    a.max_norm_active_fiber_length = number_or(c, "max_norm_active_fiber_length", a.max_norm_active_fiber_length);
    a.shallow_ascending_slope = number_or(c, "shallow_ascending_slope", a.shallow_ascending_slope);
    a.minimum_value = number_or(c, "minimum_value", a.minimum_value);
  }
  if (Node c = m.child("ForceVelocityCurve")) {
    allow_only(c, {"concentric_slope_at_vmax", "concentric_slope_near_vmax", "isometric_slope", "eccentric_slope_at_vmax",
                   "eccentric_slope_near_vmax", "max_eccentric_velocity_force_multiplier", "concentric_curviness",
                   "eccentric_curviness"});
    auto& f = p.force_velocity;
    f.concentric_slope_at_vmax = number_or(c, "concentric_slope_at_vmax", f.concentric_slope_at_vmax);
    f.concentric_slope_near_vmax = number_or(c, "concentric_slope_near_vmax", f.concentric_slope_near_vmax);
    f.isometric_slope = number_or(c, "isometric_slope", f.isometric_slope);
    f.eccentric_slope_at_vmax = number_or(c, "eccentric_slope_at_vmax", f.eccentric_slope_at_vmax);
    f.eccentric_slope_near_vmax = number_or(c, "eccentric_slope_near_vmax", f.eccentric_slope_near_vmax);
    f.max_eccentric_velocity_force_multiplier =
        number_or(c, "max_eccentric_velocity_force_multiplier", f.max_eccentric_velocity_force_multiplier);
    f.concentric_curviness = number_or(c, "concentric_curviness", f.concentric_curviness);
    f.eccentric_curviness = number_or(c, "eccentric_curviness", f.eccentric_curviness);
  }
  if (Node c = m.child("FiberForceLengthCurve")) {
    allow_only(c, {"strain_at_zero_force", "strain_at_one_norm_force", "stiffness_at_low_force",
                   "stiffness_at_one_norm_force", "curviness"});
    auto& f = p.passive_force_length;
    f.strain_at_zero_force = number_or(c, "strain_at_zero_force", f.strain_at_zero_force);
    f.strain_at_one_norm_force = number_or(c, "strain_at_one_norm_force", f.strain_at_one_norm_force);
    const auto k_low = optional_number(c, "stiffness_at_low_force");
    const auto k_iso = optional_number(c, "stiffness_at_one_norm_force");
    const auto curv = optional_number(c, "curviness");
    if (k_low && k_iso && curv) {
      f.stiffness_at_low_force = *k_low;
      f.stiffness_at_one_norm_force = *k_iso;
      f.curviness = *curv;
    } else if (k_low || k_iso || curv) {
      fail(c, "stiffness_at_low_force, stiffness_at_one_norm_force and curviness must be all set or all empty "
              "(OpenSim's rule)");
    }  // all empty: k_iso = 2/(e1 − e0), k_low = 0.2, curviness 0.75 (the struct's 0/0/−1 say so)
  }
  if (Node c = m.child("TendonForceLengthCurve")) {
    allow_only(c, {"strain_at_one_norm_force", "stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"});
    auto& t = p.tendon_force_length;
    t.strain_at_one_norm_force = number_or(c, "strain_at_one_norm_force", t.strain_at_one_norm_force);
    const auto k = optional_number(c, "stiffness_at_one_norm_force");
    const auto toe = optional_number(c, "norm_force_at_toe_end");
    const auto curv = optional_number(c, "curviness");
    if (k && toe && curv) {
      t.stiffness_at_one_norm_force = *k;
      t.norm_force_at_toe_end = *toe;
      t.curviness = *curv;
    } else if (k || toe || curv) {
      fail(c, "stiffness_at_one_norm_force, norm_force_at_toe_end and curviness must be all set or all empty "
              "(OpenSim's rule)");
    }  // all empty: k_iso = 1.375/e_iso, toe force 2/3, curviness 0.5
  }
}

struct MusclePoint {
  std::string frame;  // "ground" or a body name
  Vec3 p = Vec3::Zero();
  Node node;
};

struct ReadMuscle {
  Muscle muscle;
  std::string name;
  Node node;
  MuscleParameters params;
  std::vector<MusclePoint> points;
  std::vector<std::pair<std::string, Node>> wraps;  // wrap object name, PathWrap node
  double activation_tc = 0, deactivation_tc = 0;
  bool passive = false;  // "<muscle>_passive": a passive part (max_control 0), added to its muscle
};

ReadMuscle read_millard_muscle(Node m) {
  allow_only(m, {"appliesForce", "isDisabled", "min_control", "max_control", "GeometryPath", "optimal_force",
                 "max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle_at_optimal",
                 "max_contraction_velocity", "ignore_tendon_compliance", "ignore_activation_dynamics", "fiber_damping",
                 "default_activation", "default_fiber_length", "activation_time_constant",
                 "deactivation_time_constant", "minimum_activation", "ActiveForceLengthCurve", "ForceVelocityCurve",
                 "FiberForceLengthCurve", "TendonForceLengthCurve"});
  ReadMuscle r;
  r.name = m.attribute("name").as_string();
  r.node = m;
  const auto mu = muscle_from_osim_name(r.name, &r.passive);
  if (!mu) fail(m, "cannot tell which extraocular muscle \"" + r.name + "\" is (expected e.g. r_Lateral_Rectus or LR)");
  r.muscle = *mu;
  if (!bool_or(m, "appliesForce", true) || bool_or(m, "isDisabled", false))
    fail(m, "disabled muscle; eyesim needs all six muscles of the eye");
  if (Node n = m.child("min_control"); n && number_of(n) > 0)
    fail(n, "min_control > 0 (a floor on the excitation) is not supported");
  MuscleParameters& p = r.params;
  // OpenSim Muscle / Millard2012EquilibriumMuscle defaults for absent properties.
  p.max_isometric_force = number_or(m, "max_isometric_force", 1000);
  p.optimal_fiber_length = number_or(m, "optimal_fiber_length", 0.1);
  p.tendon_slack_length = number_or(m, "tendon_slack_length", 0.2);
  p.max_contraction_velocity = number_or(m, "max_contraction_velocity", 10);
  if (r.passive) {  // never excited: max_control 0 says so to OpenSim's optimizers
    const Node n = m.child("max_control");
    if (!n || number_of(n) != 0)
      fail(n ? n : m, "a passive part (\"" + r.name + "\") must have max_control 0: it is never excited");
  } else if (Node n = m.child("max_control")) {
    p.activation_cap = std::min(1.0, number_of(n));
  }
  if (!(p.max_isometric_force > 0)) fail(m.child("max_isometric_force"), "must be > 0");
  if (!(p.optimal_fiber_length > 0)) fail(m.child("optimal_fiber_length"), "must be > 0");
  if (!(p.tendon_slack_length >= 0)) fail(m.child("tendon_slack_length"), "must be >= 0");
  if (!(p.max_contraction_velocity > 0)) fail(m.child("max_contraction_velocity"), "must be > 0");
  if (!(p.activation_cap > 0)) fail(m.child("max_control"), "must be > 0");
  if (number_or(m, "pennation_angle_at_optimal", 0) != 0)
    fail(m.child("pennation_angle_at_optimal"), "pennate muscles are not supported (eyesim's fibres are parallel)");
  // A compliant tendon is eyesim's elastic tendon (Millard's equilibrium model, which needs fibre
  // damping: dynamics with ros2 only); a rigid one must come without damping (eyesim's rigid model
  // has none).
  const bool compliant = !bool_or(m, "ignore_tendon_compliance", false);
  const double damping = number_or(m, "fiber_damping", 0.1);
  if (bool_or(m, "ignore_activation_dynamics", false))
    fail(m.child("ignore_activation_dynamics"), "ignoring activation dynamics is not supported");
  if (compliant && !(damping > 0))
    fail(m.child("fiber_damping") ? m.child("fiber_damping") : m,
         "an elastic tendon (ignore_tendon_compliance false) needs fiber_damping > 0 (eyesim's equilibrium model)");
  if (!compliant && damping != 0)
    fail(m.child("fiber_damping") ? m.child("fiber_damping") : m,
         "fibre damping with a rigid tendon (OpenSim's default 0.1 when absent) is not supported; set fiber_damping 0");
  if (number_or(m, "minimum_activation", 0.01) != 0)
    fail(m.child("minimum_activation") ? m.child("minimum_activation") : m,
         "a minimum activation (OpenSim's default 0.01 when absent) is not supported; set minimum_activation 0");
  r.activation_tc = number_or(m, "activation_time_constant", 0.010);
  r.deactivation_tc = number_or(m, "deactivation_time_constant", 0.040);
  if (!(r.activation_tc > 0)) fail(m.child("activation_time_constant"), "must be > 0");
  if (!(r.deactivation_tc > 0)) fail(m.child("deactivation_time_constant"), "must be > 0");
  p.rigid_tendon = !compliant;
  if (compliant) p.fiber_damping = damping;
  p.curve_length_offset = 0;  // OpenSim reads its curves at the plain fibre length
  read_curves(m, p);
  try {
    build_muscle_curves(p);
  } catch (const std::invalid_argument& e) {
    fail(m, std::string("curve parameters: ") + e.what());
  }

  const Node gp = m.child("GeometryPath");
  if (!gp) fail(m, "no GeometryPath");
  allow_only(gp, {"PathPointSet", "PathWrapSet"});
  for (Node pt : gp.child("PathPointSet").child("objects").children()) {
    if (pt.type() != pugi::node_element) continue;
    if (std::string(pt.name()) != "PathPoint")
      fail(pt, "unsupported path point type (only fixed PathPoints; eyesim's pulleys are orbit-fixed via points)");
    allow_only(pt, {"location", "body", "socket_parent_frame_connectee_name"});
    MusclePoint mp;
    mp.node = pt;
    mp.p = vec3_of(pt.child("location"));
    mp.frame = last_component(text_of(pt.child("socket_parent_frame_connectee_name")));
    if (mp.frame.empty()) mp.frame = text_of(pt.child("body"));
    if (mp.frame.empty()) fail(pt, "path point without a frame");
    r.points.push_back(mp);
  }
  for (Node w : gp.child("PathWrapSet").child("objects").children()) {
    if (w.type() != pugi::node_element) continue;
    if (std::string(w.name()) != "PathWrap") fail(w, "unsupported path wrap type");
    allow_only(w, {"wrap_object", "method", "range"});
    if (Node rg = w.child("range")) {
      const auto v = numbers_of(rg);
      if (v.size() != 2 || v[0] != -1 || v[1] != -1)
        fail(rg, "a wrap restricted to some path segments is not supported (range must be -1 -1)");
    }
    r.wraps.emplace_back(text_of(w.child("wrap_object")), w);
  }
  return r;
}

// τ on one file coordinate from a SpringGeneralizedForce or an ExpressionBasedCoordinateForce.
void add_tissue_force(Node f, std::map<std::string, TissueCoefficients>& tissue) {
  const std::string kind = f.name();
  if (!bool_or(f, "appliesForce", true) || bool_or(f, "isDisabled", false)) fail(f, "disabled force");
  const std::string coord = text_of(f.child("coordinate"));
  if (coord.empty()) fail(f, "no <coordinate>");
  TissueCoefficients& t = tissue[coord];
  t.sources.push_back(f);
  if (kind == "SpringGeneralizedForce") {
    allow_only(f, {"appliesForce", "isDisabled", "coordinate", "stiffness", "rest_length", "viscosity"});
    if (number_or(f, "rest_length", 0) != 0)
      fail(f.child("rest_length"), "a tissue rest pose away from primary position is not supported (rest_length must be 0)");
    t.linear += number_or(f, "stiffness", 0);
    t.viscous += number_or(f, "viscosity", 0);
    return;
  }
  allow_only(f, {"appliesForce", "isDisabled", "coordinate", "expression"});
  const Poly p = parse_polynomial(text_of(f.child("expression")), f.child("expression"));
  for (const auto& [k, c] : p) {
    if (c == 0) continue;
    if (k == std::pair{1, 0}) t.linear -= c;
    else if (k == std::pair{3, 0}) t.cubic -= c;
    else if (k == std::pair{0, 1}) t.viscous -= c;
    else
      fail(f.child("expression"), "term q^" + std::to_string(k.first) + "*qdot^" + std::to_string(k.second) +
                                      " is not representable (eyesim's tissue is k·e + k3·e^3 + c·ė: q, q^3 and qdot only)");
  }
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace

OsimImport parse_osim_model(std::string_view xml, const std::string& source) {
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(xml.data(), xml.size());
  if (!ok) {
    const auto upto = xml.substr(0, std::min(static_cast<size_t>(ok.offset), xml.size()));
    const long line = 1 + std::count(upto.begin(), upto.end(), '\n');
    throw InputError(source + ":" + std::to_string(line), std::string("not valid XML: ") + ok.description());
  }
  const Node root = doc.child("OpenSimDocument");
  if (!root) throw InputError(source, "not an OpenSim model (no <OpenSimDocument>)");
  const Node model_node = root.child("Model");
  if (!model_node) fail(root, "no <Model>");
  allow_only(root, {"Model"});

  OsimImport out;
  OculomotorModel& model = out.model;
  model.name = model_node.attribute("name").as_string();
  if (model.name.empty()) model.name = "osim-model";
  model.source = source;
  model.description = "imported from the OpenSim model " + model.name + " (" + source + ")";
  for (Muscle mu : kAllMuscles) model.published_path_length[mu] = std::numeric_limits<double>::quiet_NaN();
  auto warn = [&](Node n, const std::string& what) { out.warnings.push_back(path_of(n) + ": " + what); };

  allow_only(model_node, {"Ground", "gravity", "credits", "publications", "length_units", "force_units", "defaults",
                          "BodySet", "JointSet", "ControllerSet", "ConstraintSet", "ForceSet", "MarkerSet",
                          "ContactGeometrySet", "ComponentSet", "ProbeSet"});
  if (Node u = model_node.child("length_units"); u && text_of(u) != "meters") fail(u, "lengths must be in meters");
  if (Node u = model_node.child("force_units"); u && text_of(u) != "N") fail(u, "forces must be in N");
  if (Node g = model_node.child("Ground")) {
    allow_only(g, {"components"});
    for (Node c : g.child("components").children()) {
      if (c.type() != pugi::node_element) continue;
      if (std::string(c.name()) != "PhysicalOffsetFrame") fail(c, "unsupported component of ground");
      allow_only(c, {"socket_parent_connectee_name", "translation", "orientation"});  // a frame for meshes only
    }
  }
  // Gravity: every body's mass centre must be its joint centre (checked below), so it exerts no torque.

  // Bodies and joints.
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  for (Node b : model_node.child("BodySet").child("objects").children()) {
    if (b.type() != pugi::node_element) continue;
    if (std::string(b.name()) != "Body") fail(b, "unsupported body type");
    if (std::string(b.attribute("name").as_string()) == "ground") {  // OpenSim 3's ground body
      allow_only(b, {"mass", "mass_center", "inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy", "inertia_xz",
                     "inertia_yz", "Joint", "WrapObjectSet"});
      for (Node w : b.child("WrapObjectSet").child("objects").children())
        if (w.type() == pugi::node_element) fail(w, "wrap objects on ground are not supported");
      continue;
    }
    bodies.push_back(read_body(b));
    for (Node j : b.child("Joint").children()) {
      if (j.type() != pugi::node_element) continue;
      if (std::string(j.name()) != "CustomJoint") fail(j, "unsupported joint type (only CustomJoint)");
      joints.push_back(read_custom_joint(j, bodies.back().name));
    }
  }
  for (Node j : model_node.child("JointSet").child("objects").children()) {
    if (j.type() != pugi::node_element) continue;
    if (std::string(j.name()) != "CustomJoint") fail(j, "unsupported joint type (only CustomJoint)");
    joints.push_back(read_custom_joint(j, ""));
  }
  if (bodies.empty() || bodies.size() > 2) fail(model_node.child("BodySet"), "expected one or two eye bodies");
  auto body_named = [&](const std::string& name) -> Body* {
    for (auto& b : bodies)
      if (b.name == name) return &b;
    return nullptr;
  };
  auto joint_of = [&](const std::string& body) -> const Joint* {
    for (const auto& j : joints)
      if (j.child_body == body) return &j;
    return nullptr;
  };
  for (const auto& j : joints)
    if (!body_named(j.child_body)) fail(j.node, "child body \"" + j.child_body + "\" is not in the BodySet");
  for (const auto& b : bodies)
    if (!joint_of(b.name)) fail(b.node, "body without a joint to ground");

  // Forces: six muscles of one eye, tissue on that eye's coordinates.
  std::vector<ReadMuscle> muscles;
  std::map<std::string, TissueCoefficients> tissue;
  for (Node f : model_node.child("ForceSet").child("objects").children()) {
    if (f.type() != pugi::node_element) continue;
    const std::string kind = f.name();
    if (kind == "Millard2012EquilibriumMuscle") muscles.push_back(read_millard_muscle(f));
    else if (kind == "SpringGeneralizedForce" || kind == "ExpressionBasedCoordinateForce") add_tissue_force(f, tissue);
    else fail(f, "unsupported force type");
  }
  // Muscles, grouped by the eye body they insert on: one muscled eye (UPAT; the other eye is its
  // mirror image) or two (eyesim's export: each eye its own parameters). A "<muscle>_passive"
  // companion (eyesim's export of passive_force_scale > active_force_scale) joins its muscle.
  for (const auto& m : muscles) {
    if (m.points.size() < 2 || m.points.size() > 3)
      fail(m.node, "path with " + std::to_string(m.points.size()) +
                       " points; eyesim's path is origin, pulley (optional), insertion");
    const MusclePoint& ins = m.points.back();
    if (ins.frame == "ground") fail(ins.node, "the last path point (insertion) must be on the eye");
    if (!body_named(ins.frame)) fail(ins.node, "unknown frame \"" + ins.frame + "\"");
    for (size_t k = 0; k + 1 < m.points.size(); ++k)
      if (m.points[k].frame != "ground")
        fail(m.points[k].node, "origin and pulley must be fixed in ground (the orbit)");
  }
  struct EyeMuscles {
    std::string body;
    PerMuscle<const ReadMuscle*> main{}, passive{};
  };
  std::vector<EyeMuscles> groups;
  for (const auto& m : muscles) {
    const std::string& b = m.points.back().frame;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const EyeMuscles& e) { return e.body == b; });
    if (g == groups.end()) g = groups.insert(groups.end(), EyeMuscles{b, {}, {}});
    const ReadMuscle*& slot = m.passive ? g->passive[m.muscle] : g->main[m.muscle];
    if (slot)
      fail(m.node, "a second " + std::string(muscle_name(m.muscle)) + (m.passive ? " passive part" : "") + " on \"" + b +
                       "\" (the first is \"" + slot->name + "\")");
    slot = &m;
  }
  if (groups.empty()) groups.push_back(EyeMuscles{});
  for (const EyeMuscles& g : groups)
    for (Muscle mu : kAllMuscles) {
      if (!g.main[mu])
        fail(model_node.child("ForceSet"), "no " + std::string(muscle_long_name(mu)) +
                                               (g.passive[mu] ? " for the passive part \"" + g.passive[mu]->name + "\"" : "") +
                                               " (eyesim needs all six muscles)");
      if (const ReadMuscle* c = g.passive[mu]) {
        const ReadMuscle& m = *g.main[mu];
        bool same = c->points.size() == m.points.size() && c->wraps.size() == m.wraps.size() &&
                    c->params.optimal_fiber_length == m.params.optimal_fiber_length &&
                    c->params.tendon_slack_length == m.params.tendon_slack_length &&
                    c->params.passive_force_length == m.params.passive_force_length &&
                    c->params.active_force_length == m.params.active_force_length;
        for (size_t k = 0; same && k < c->points.size(); ++k)
          same = c->points[k].frame == m.points[k].frame && c->points[k].p == m.points[k].p;
        for (size_t k = 0; same && k < c->wraps.size(); ++k) same = c->wraps[k].first == m.wraps[k].first;
        if (!same)
          fail(c->node, "a passive part must have its muscle's path points, wraps, optimal fibre length, tendon slack "
                        "length and force-length curves (\"" + m.name + "\")");
      }
    }
  if (groups.size() > 2) fail(model_node.child("ForceSet"), "muscles on more than two bodies");
  const bool both = groups.size() == 2;
  const std::string eye_body = groups.front().body;
  if (both && bodies.size() != 2) fail(model_node.child("BodySet"), "expected two eye bodies");
  Body& eye = *body_named(eye_body);
  const Joint& eye_joint = *joint_of(eye_body);
  const Body* other = nullptr;
  for (const auto& b : bodies)
    if (b.name != eye_body) other = &b;
  const Joint* other_joint = other ? joint_of(other->name) : nullptr;

  // Sides and interpupillary distance, in eyesim axes (x = subject's right).
  const Vec3 c_eye = osim_to_eyesim_axes(eye_joint.p_GCentre);
  if (other) {
    const Vec3 d = osim_to_eyesim_axes(other_joint->p_GCentre) - c_eye;
    if (std::abs(d.y()) > kExactTolerance || std::abs(d.z()) > kExactTolerance || d.x() == 0)
      fail(other_joint->node, "the eye centres must lie on one left-right line (same height and depth)");
    out.muscled_side = d.x() < 0 ? Side::Right : Side::Left;
    model.interpupillary_distance = std::abs(d.x());
  } else {
    const std::string n = eye_body;
    out.muscled_side = (n.rfind("l_", 0) == 0 || n.rfind("left", 0) == 0 || n.rfind("L_", 0) == 0) ? Side::Left : Side::Right;
    model.interpupillary_distance = 0.062;
    warn(eye.node, "only one eye body: taken as the " + std::string(side_name(out.muscled_side)) +
                       " eye (from its name), interpupillary distance 62 mm, the other eye its mirror image");
  }
  const Side side = out.muscled_side;
  out.both_muscled = both;
  out.coordinates.push_back(fick_map(eye_joint, side));
  if (other_joint) out.coordinates.push_back(fick_map(*other_joint, other_side(side)));
  auto check_muscled_coordinates = [&](const Joint& j) {
    for (const auto& c : j.coordinates) {
      if (c.locked) fail(c.node, "locked coordinate of the muscled eye is not supported");
      if (c.clamped) fail(c.node, "clamped coordinate range (a joint limit) is not supported");
      if (c.prescribed) fail(c.node, "prescribed coordinate is not supported");
      if (c.default_value != 0) warn(c.node, "default_value " + fmt(c.default_value) + " not imported (initial pose)");
    }
  };
  check_muscled_coordinates(eye_joint);
  if (other_joint && both) check_muscled_coordinates(*other_joint);
  if (other_joint && !both)
    for (const auto& c : other_joint->coordinates)
      if (c.locked || c.clamped || c.prescribed)
        warn(c.node, std::string(c.locked ? "locked" : c.clamped ? "clamped" : "prescribed") +
                         " coordinate of the eye without muscles not imported: that eye is the mirror image of the "
                         "muscled eye and moves under its own innervation");

  // Tissue forces must act on a muscled eye's coordinates.
  for (const auto& [coord, t] : tissue) {
    bool found = false;
    for (size_t e = 0; e < (both ? 2u : 1u); ++e) {
      const auto& names = out.coordinates[e].names;
      found |= std::find(names.begin(), names.end(), coord) != names.end();
    }
    if (!found)
      fail(t.sources.front(), "tissue force on \"" + coord +
                                  "\", not a coordinate of the muscled eye; the other eye is its mirror image");
  }

  // One muscled eye, in its own O/E frames (a left eye's points keep the head axes, frames.hpp).
  // `label` prefixes its notes when both eyes are muscled.
  auto build_eye = [&](const EyeMuscles& g, const Body& body, const Joint& joint, const OsimCoordinateMap& map,
                       Side s, const Body* unmuscled) {
    const std::string label = both ? std::string(side_name(s)) + " " : "";
    std::vector<const ReadMuscle*> own;
    for (Muscle mu : kAllMuscles) {
      own.push_back(g.main[mu]);
      if (g.passive[mu]) own.push_back(g.passive[mu]);
    }
    // Globe: mass, inertia = 2/5·m·R², R = the common wrap-sphere radius.
    double R = 0;
    for (const ReadMuscle* m : own) {
      if (m->wraps.empty()) fail(m->node, "path without a wrap object; eyesim always wraps the path over the globe");
      for (const auto& [wname, wnode] : m->wraps) {
        const auto it = body.wraps.find(wname);
        if (it == body.wraps.end())
          fail(wnode, "wrap object \"" + wname + "\" is not on the eye body \"" + body.name + "\"");
        if (R == 0) R = it->second.radius;
        else if (std::abs(it->second.radius - R) > kExactTolerance * R)
          fail(it->second.node, "wrap spheres of different radii; eyesim's globe is one sphere");
      }
    }
    auto check_body = [&](const Body& b) {
      if (!is_zero(b.mass_center)) fail(b.node.child("mass_center"), "the mass centre must be the globe centre");
      if (!(b.mass > 0)) fail(b.node, "mass must be > 0");
      const double I = 0.4 * b.mass * R * R;
      const auto& in = b.inertia;
      for (int k = 0; k < 3; ++k)
        if (std::abs(in[k] - I) > 1e-6 * I || std::abs(in[k + 3]) > 1e-6 * I)
          fail(b.node, "inertia (" + fmt(in[0]) + ", " + fmt(in[1]) + ", " + fmt(in[2]) + ", " + fmt(in[3]) + ", " +
                           fmt(in[4]) + ", " + fmt(in[5]) + ") is not the uniform sphere's 2/5·m·R² = " + fmt(I) +
                           " kg·m² of the " + fmt(R * 1e3) + " mm wrap sphere; eyesim derives the inertia from those");
    };
    check_body(body);
    if (unmuscled) check_body(*unmuscled);

    EyeModel e;
    e.side = s;
    e.globe_radius = R;
    e.globe_mass = body.mass;
    // Activation dynamics: one pair of time constants per eye.
    e.activation_time_constant = own.front()->activation_tc;
    e.deactivation_time_constant = own.front()->deactivation_tc;
    for (const ReadMuscle* m : own)
      if (m->activation_tc != e.activation_time_constant || m->deactivation_tc != e.deactivation_time_constant)
        fail(m->node, "activation/deactivation time constants differ between muscles; eyesim has one pair per eye");

    // Geometry: ground points relative to the eye centre, eye points in the body frame, both turned
    // into eyesim axes (this eye's O and E frames).
    for (Muscle mu : kAllMuscles) {
      const ReadMuscle& m = *g.main[mu];
      MuscleParameters p = m.params;
      const Vec3 p_GOri = m.points.front().p;
      const Vec3 p_GPul = m.points[m.points.size() - 2].p;
      p.p_OOri = osim_to_eyesim_axes(p_GOri - joint.p_GCentre);
      p.p_OPul = osim_to_eyesim_axes(p_GPul - joint.p_GCentre);
      p.p_EIns = osim_to_eyesim_axes(m.points.back().p);
      if (m.points.size() == 2)
        out.warnings.push_back(path_of(m.node) + ": two path points; the pulley is the origin (a straight path to the globe)");
      // A loader adjustment, not an invariant: an insertion a rounding's width inside the wrap
      // sphere is projected onto it (finalize_eye_model below refuses any still inside).
      const double b = p.p_EIns.norm();
      if (b < R && b >= R - kInsertionRoundingTolerance) {
        p.p_EIns *= R / b;
        model.notes.push_back(label + std::string(muscle_name(mu)) + " insertion was " + fmt((R - b) * 1e3) +
                              " mm inside the wrap sphere; projected onto it");
      } else if (b > R + 0.2e-3) {
        model.notes.push_back(label + std::string(muscle_name(mu)) + " insertion lies " + fmt((b - R) * 1e3) +
                              " mm outside the wrap sphere; its path keeps a short tangent segment there");
      }
      // A passive part adds F_max_c·f_PE: passive_force_scale = (F_max + F_max_c)/F_max.
      if (const ReadMuscle* c = g.passive[mu]) {
        p.passive_force_scale = (m.params.max_isometric_force + c->params.max_isometric_force) / m.params.max_isometric_force;
        model.notes.push_back(label + std::string(muscle_name(mu)) + ": passive part \"" + c->name +
                              "\" gives passive_force_scale " + fmt(p.passive_force_scale));
      }
      (s == side ? out.muscle_names : out.other_muscle_names)[mu] = m.name;
      e.muscles[mu] = p;
    }

    // Tissue: the same polynomial on each of the eye's three coordinates is eyesim's
    // TissueLaw::FickCoordinates, applied as in the file (docs/interop.md §Orbital tissue).
    bool any = false;
    for (int k = 0; k < 3; ++k) any |= tissue.count(map.names[k]) > 0;
    if (any) {
      std::array<TissueCoefficients, 3> fick;  // per anatomical angle: τ_f = −k·f − k3·f³ − c·ḟ
      for (int k = 0; k < 3; ++k) {
        const auto it = tissue.find(map.names[k]);
        if (it == tissue.end())
          fail(model_node.child("ForceSet"), "no tissue force on \"" + map.names[k] +
                                                 "\" while the other coordinates have one; eyesim's tissue is isotropic");
        const double a = map.scale[k];  // f = a·q: τ_f = τ_q / a
        fick[k] = {it->second.linear / (a * a), it->second.cubic / (a * a * a * a), it->second.viscous / (a * a),
                   it->second.sources};
      }
      for (int k = 1; k < 3; ++k) {
        auto differs = [](double x, double y) { return std::abs(x - y) > kExactTolerance * std::max(std::abs(x), std::abs(y)); };
        if (differs(fick[k].linear, fick[0].linear) || differs(fick[k].cubic, fick[0].cubic) ||
            differs(fick[k].viscous, fick[0].viscous))
          fail(fick[k].sources.front(), "tissue coefficients differ between coordinates; eyesim's tissue is isotropic");
      }
      if (fick[0].linear < 0 || fick[0].cubic < 0 || fick[0].viscous < 0)
        fail(fick[0].sources.front(), "tissue force must restore and damp (stiffness, cubic and viscosity >= 0)");
      e.tissue.law = TissueLaw::FickCoordinates;
      e.tissue.k_linear = fick[0].linear;
      e.tissue.k_cubic = fick[0].cubic;
      e.tissue.viscosity = fick[0].viscous;
      model.notes.push_back(label + "orbital tissue: the file's per-coordinate law Q = -" + fmt(fick[0].linear) + " q - " +
                            fmt(fick[0].cubic) + " q^3 - " + fmt(fick[0].viscous) +
                            " qdot on each Fick angle (eyesim's fick_coordinates tissue law)");
    } else {
      model.notes.push_back(label + "no orbital tissue in the file: the globe is held by its muscles alone");
    }
    e.metabolics = MetabolicParameters{};
    // The one gate to the solvers (finalize.hpp); a broken invariant is reported at the file's node
    // that holds the offending value (the path point for geometry, else the muscle).
    try {
      finalize_eye_model(e);
    } catch (const ModelInvariantError& x) {
      const ModelIssue& i = x.issue();
      if (!i.muscle) fail(body.node, i.problem);
      const ReadMuscle& m = *g.main[*i.muscle];
      switch (i.field) {
        case ModelField::Origin: fail(m.points.front().node, i.problem);
        case ModelField::Pulley: fail(m.points[m.points.size() - 2].node, i.problem);
        case ModelField::Insertion: fail(m.points.back().node, i.problem);
        default: fail(m.node, i.problem);
      }
    }
    return e;
  };

  EyeModel right, left;
  if (both) {
    const EyeModel first = build_eye(groups[0], eye, eye_joint, out.coordinates[0], side, nullptr);
    const auto g1 = std::find_if(groups.begin(), groups.end(), [&](const EyeMuscles& g) { return g.body == other->name; });
    if (g1 == groups.end()) fail(other->node, "muscles on an unknown body");
    const EyeModel second = build_eye(*g1, *other, *other_joint, out.coordinates[1], other_side(side), nullptr);
    right = side == Side::Right ? first : second;
    left = side == Side::Right ? second : first;
  } else {
    // The canonical right eye (a muscled left eye's geometry mirrored) and its mirror image.
    right = build_eye(groups[0], eye, eye_joint, out.coordinates[0], side, other);
    if (side == Side::Left) {
      right = mirror_eye_model(right);
      right.side = Side::Right;
    }
    left = mirror_eye_model(right);
    if (other) (side == Side::Right ? left : right).globe_mass = other->mass;
  }
  // Couplings: linear CoordinateCouplerConstraints, in anatomical terms.
  auto locate = [&](const std::string& coord, Node where) -> std::pair<const OsimCoordinateMap*, int> {
    for (const auto& cm : out.coordinates)
      for (int k = 0; k < 3; ++k)
        if (cm.names[k] == coord) return {&cm, k};
    fail(where, "unknown coordinate \"" + coord + "\"");
  };
  for (Node c : model_node.child("ConstraintSet").child("objects").children()) {
    if (c.type() != pugi::node_element) continue;
    if (std::string(c.name()) != "CoordinateCouplerConstraint") fail(c, "unsupported constraint type");
    allow_only(c, {"isEnforced", "isDisabled", "coupled_coordinates_function", "independent_coordinate_names",
                   "dependent_coordinate_name", "scale_factor"});
    if (!bool_or(c, "isEnforced", true) || bool_or(c, "isDisabled", false)) {
      warn(c, "constraint not enforced in the file; skipped");
      continue;
    }
    const Linear f = read_function(c, "coupled_coordinates_function");
    if (f.intercept != 0 || f.constant) fail(c, "only linear couplings through 0 are supported");
    std::istringstream in(text_of(c.child("independent_coordinate_names")));
    std::vector<std::string> ind;
    for (std::string s; in >> s;) ind.push_back(s);
    if (ind.size() != 1) fail(c, "a coupling must have exactly one independent coordinate");
    const auto [dmap, dk] = locate(text_of(c.child("dependent_coordinate_name")), c);
    const auto [imap, ik] = locate(ind[0], c);
    if (dmap == imap) fail(c, "a coupling within one eye is not supported");
    OsimCoupling cp;
    cp.element = path_of(c);
    cp.dependent_side = dmap->side;
    cp.dependent = dk;
    cp.independent_side = imap->side;
    cp.independent = ik;
    // q_d = scale·slope·q_i, fick_d = a_d·q_d, fick_i = a_i·q_i.
    cp.ratio = dmap->scale[dk] * number_or(c, "scale_factor", 1) * f.slope / imap->scale[ik];
    out.couplings.push_back(cp);
  }
  if (!out.couplings.empty()) {
    static const char* kAngle[3] = {"h", "v", "t"};
    std::string desc;
    for (const auto& cp : out.couplings)
      desc += std::string(desc.empty() ? "" : ", ") + kAngle[cp.dependent] + "_" + (cp.dependent_side == Side::Right ? "R" : "L") +
              " = " + fmt(cp.ratio) + "·" + kAngle[cp.independent] + "_" + (cp.independent_side == Side::Right ? "R" : "L");
    model.notes.push_back("the file couples the eyes (" + desc +
                          "); eyesim does not constrain one eye to the other: each eye follows its own innervation, "
                          "and the mirror-image eye driven by the mirrored commands makes the same movement (in OpenSim the "
                          "constraint also loads the muscled eye with the other globe's inertia; here each globe carries "
                          "its own)");
  }

  // Skipped, non-physical sets: reported.
  for (Node c : model_node.child("ControllerSet").child("objects").children())
    if (c.type() == pugi::node_element)
      warn(c, "controller skipped (eyesim drives the muscles itself; with --excitations the file's excitations replace it)");
  for (Node p : model_node.child("ProbeSet").child("objects").children())
    if (p.type() == pugi::node_element) warn(p, "probe skipped (an output, not physics)");
  for (Node p : model_node.child("ContactGeometrySet").child("objects").children())
    if (p.type() == pugi::node_element) fail(p, "contact geometry is not supported");
  for (Node p : model_node.child("ComponentSet").child("objects").children())
    if (p.type() == pugi::node_element) fail(p, "unsupported component");

  // Both eyes: the file's two muscled eyes, or the canonical right eye and its mirror image
  // (DESIGN.md §2).
  model.right = right;
  model.left = left;
  if (both)
    model.notes.push_back("both eyes have their own muscles in the file: each is imported with its own parameters");
  else
    model.notes.push_back("the " + std::string(side_name(other_side(side))) + " eye is the mirror image of the " +
                          std::string(side_name(side)) + " eye, whose muscles the file defines");
  for (const auto& w : out.warnings) model.notes.push_back("osim: " + w);
  for (const OsimCoordinateMap& cm : out.coordinates) {
    OpenSimNames& names = model.opensim_names[cm.side == Side::Right ? 0 : 1];
    names.joint = cm.joint;
    names.coordinates = cm.names;
    names.coordinate_scale = cm.scale;
  }
  model.opensim_names[side == Side::Right ? 0 : 1].muscles = out.muscle_names;
  if (both) model.opensim_names[side == Side::Right ? 1 : 0].muscles = out.other_muscle_names;
  return out;
}

OsimImport import_osim_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open .osim file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_osim_model(ss.str(), path);
}

OculomotorModel load_osim_model(const std::string& path) { return import_osim_file(path).model; }

}  // namespace eyesim
