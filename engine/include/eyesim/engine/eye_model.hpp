#pragma once
/// The immutable parameters of the oculomotor plant (DESIGN.md §1, STYLE.md §2): plain data,
/// loaded from a model file (model_io.hpp) or an .osim file (osim_import.hpp), SI units inside, one
/// EyeModel per eye. A clinical edit is a function from model to model; every model reaches the
/// solvers through finalize_eye_model (finalize.hpp), which checks its invariants and builds the
/// derived data (curves, path constants); solvers take `const EyeModel&` and keep no state.
#include <array>
#include <string>
#include <vector>

#include "eyesim/engine/frames.hpp"
#include "eyesim/engine/lti_muscle.hpp"
#include "eyesim/engine/muscle_curves.hpp"
#include "eyesim/engine/muscles.hpp"

namespace eyesim {

/// The four Millard curves of one muscle, built from its curve parameters by finalize_eye_model().
struct MuscleCurves {
  SmoothSegmentedCurve active_force_length;   ///< f_L(l/l_opt)
  SmoothSegmentedCurve passive_force_length;  ///< f_PE(l/l_opt)
  SmoothSegmentedCurve force_velocity;        ///< f_V(v/(v_max·l_opt)), v < 0 shortening
  SmoothSegmentedCurve tendon_force_length;   ///< f_T(l_t/l_ts), used only with an elastic tendon
  /// force_velocity(0): f_V of a fibre at rest, bit for bit, kept because the statics (every
  /// equilibrium, torque balance and innervation) evaluate the muscles at zero speed only.
  double force_velocity_at_rest = 1;
  /// The parameter sets the curves were built from (set by build_muscle_curves): finalize_eye_model
  /// rebuilds only when a muscle's parameters differ from them, so re-finalizing an edited model
  /// (whose edits never touch the curves) costs no curve construction.
  bool built = false;
  ActiveForceLengthParams built_active_force_length;
  PassiveForceLengthParams built_passive_force_length;
  ForceVelocityParams built_force_velocity;
  TendonForceLengthParams built_tendon_force_length;
};

/// One extraocular muscle (docs/model.md §Muscle path, §Hill muscle).
struct MuscleParameters {
  Vec3 p_OOri = Vec3::Zero();  ///< origin [m], orbit frame O (head-fixed)
  Vec3 p_OPul = Vec3::Zero();  ///< pulley [m], O: a fixed via point, or its primary-position point if coordinated_pulley
  /// false: the paper's passive pulley, fixed in the orbit. true: Demer's coordinated pulley, which
  /// translates anteroposteriorly with the insertion (active_pulley.hpp; set for the recti by the
  /// model file's "pulleys": "coordinated").
  bool coordinated_pulley = false;
  Vec3 p_EIns = Vec3::Zero();  ///< insertion [m], eye frame E (globe-fixed)
  double max_isometric_force = 0;       ///< F_max [N]
  double optimal_fiber_length = 0;      ///< l_opt [m]
  double tendon_slack_length = 0;       ///< l_ts [m]
  double max_contraction_velocity = 0;  ///< v_max [l_opt/s]
  double activation_cap = 1.0;          ///< upper bound of the activation, in [0, 1] (0: a complete palsy)
  /// The muscle's tetanic force in units of F_max (>= 1). F_max and the activation scale are the
  /// seed's, i.e. the largest force of *fixation* (the seed's F_max comes from Collins' in-vivo
  /// fixation data); a saccadic burst drives the muscle beyond it, up to
  /// burst_reserve · activation_cap (max_dynamic_activation). Statics and the innervation keep
  /// the activation within activation_cap (docs/model.md §Burst force reserve).
  double burst_reserve = 1.0;
  double active_force_scale = 1.0;      ///< multiplies the active (contractile) force, >= 0
  double passive_force_scale = 1.0;     ///< multiplies the passive force f_PE (fibrosis: > 1), >= 0
  /// δ: the force–length curves are read at l~ = (L − l_ts)/l_opt − δ (dimensionless). Set by
  /// the loader from the model's primary_norm_fiber_length (docs/model.md §Operating point);
  /// a fixed property of the muscle that clinical edits keep.
  double curve_length_offset = 0;
  bool rigid_tendon = true;             ///< false: elastic tendon (dynamics with ROS2 only; statics assume rigid)
  double fiber_damping = 0.1;           ///< β, elastic tendons only (OpenSim's Millard default)
  /// The force law (lti_muscle.hpp): Hill (the Millard curves below) or the length–tension–
  /// innervation law with the constants `lti`; the Lti law uses f_V and the rigid tendon only.
  MuscleLaw law = MuscleLaw::Hill;
  LtiLawParameters lti;
  ActiveForceLengthParams active_force_length;
  PassiveForceLengthParams passive_force_length;
  ForceVelocityParams force_velocity;
  TendonForceLengthParams tendon_force_length;
  MuscleCurves curves;  ///< derived from the four parameter sets above
  /// The pose-independent parts of the path (norms, tangent lengths, tangent angles), derived from
  /// p_OOri, p_OPul, p_EIns and the globe radius by update_path_constants (muscle_path.hpp).
  /// compute_muscle_path uses them only while those inputs are exactly the ones they were derived
  /// from (it compares), so an edit that forgets to refresh them costs speed, never correctness.
  struct PathConstants {
    Vec3 p_OOri = Vec3::Zero(), p_OPul = Vec3::Zero(), p_EIns = Vec3::Zero();
    double globe_radius = -1;  ///< < 0: never derived
    double pulley_distance = 0, insertion_distance = 0;  ///< a = |P|, b = |I| [m]
    Vec3 P_hat = Vec3::Zero(), I_hat_E = Vec3::Zero();
    double tangent_P = 0, tangent_I = 0;  ///< √(a² − R²), √(b² − R²) [m]
    double alpha_P = 0, alpha_I = 0;      ///< acos(R/a), acos(R/b) [rad]
    double origin_to_pulley = 0;          ///< |P − origin| [m]
  } path_constants;
};

/// How the tissue's polynomial is applied (docs/model.md §Orbital tissue).
enum class TissueLaw {
  /// Seed eq. 3: a torque of magnitude k_linear·e + k_cubic·e³ about the rotation axis (e = the
  /// rotation angle from primary), viscous torque −c·ω. Isotropic; eyesim's own models.
  RotationAxis,
  /// The OpenSim eye models' form (UPAT's ExpressionBasedCoordinateForce): on each Fick coordinate
  /// q_k a generalized force −(k_linear·q_k + k_cubic·q_k³) − c·q̇_k. Imported from .osim files.
  FickCoordinates,
};

/// Passive orbital tissue (seed eq. 3 with the cubic term).
struct OrbitalTissueParameters {
  TissueLaw law = TissueLaw::RotationAxis;
  double k_linear = 0;   ///< [N·m/rad]
  double k_cubic = 0;    ///< [N·m/rad³]
  double viscosity = 0;  ///< [N·m·s/rad], used by dynamics only
};

/// Umberger 2003 metabolic-model parameters shared by an eye's muscles (metabolics.hpp).
struct MetabolicParameters {
  double specific_tension = 0.25e6;   ///< σ [Pa], for the muscle mass
  double density = 1059.7;            ///< ρ [kg/m³]
  double slow_twitch_fraction = 0.15; ///< r; the seed's 15 % slow / 85 % fast
  double aerobic_factor = 1.5;        ///< S (1.5 aerobic, 1.0 anaerobic)
  double minimum_heat_rate = 1.0;     ///< [W/kg] floor on Ḣ_AM + Ḣ_SL; 0 disables it
  double smoothing = 1e-6;            ///< ε of the smoothed A^0.6 used as an objective
};

/// One eye. Geometry is expressed in this eye's O/E frames (frames.hpp); the left eye's points
/// are the mirror images of the right eye's.
struct EyeModel {
  Side side = Side::Right;
  double globe_radius = 0;  ///< [m], also the wrap sphere of every muscle
  double globe_mass = 0;    ///< [kg]
  PerMuscle<MuscleParameters> muscles;
  OrbitalTissueParameters tissue;
  double activation_time_constant = 0;    ///< [s]
  double deactivation_time_constant = 0;  ///< [s]
  MetabolicParameters metabolics;

  const MuscleParameters& muscle(Muscle m) const { return muscles[m]; }
};

/// The names an OpenSim model file gives one eye's joint, coordinates and muscles (empty for
/// eyesim's own model files). Fick angle k = coordinate_scale[k] · file coordinate k (±1).
struct OpenSimNames {
  std::string joint;                          ///< e.g. "Right_Eye_Joint"
  std::array<std::string, 3> coordinates;     ///< for h, v, t, e.g. "r_eye_add_abd"
  std::array<double, 3> coordinate_scale{1, 1, 1};
  PerMuscle<std::string> muscles;             ///< e.g. "r_Lateral_Rectus"; empty if the file has none
};

/// Both eyes and the head geometry, as loaded from one model file.
struct OculomotorModel {
  std::string name;         ///< e.g. "openeyesim-2016"
  std::string description;  ///< one line, from the file
  std::string source;       ///< where it was loaded from ("built-in" or a path)
  double interpupillary_distance = 0;  ///< [m]; eye centres at (±IPD/2, 0, 0) in H
  EyeModel right, left;
  std::vector<std::string> notes;  ///< documented oddities and loader adjustments, for display
  /// Whole path lengths at primary position as published with the model [m] (the seed's Table 1
  /// "Length" row); NaN where the file has none. Reference data for validation, never physics.
  PerMuscle<double> published_path_length;
  /// Set when the model came from a .osim file: names for storage-file columns (index 0 right,
  /// 1 left eye), so that trajectories written for it load in OpenSim.
  std::array<OpenSimNames, 2> opensim_names;

  const EyeModel& eye(Side s) const { return s == Side::Right ? right : left; }
  /// Position of the eye's globe centre (origin of its O frame) in H [m].
  Vec3 p_HEye(Side s) const;
};

/// The largest activation the dynamics lets `muscle` reach: burst_reserve · activation_cap.
inline double max_dynamic_activation(const MuscleParameters& muscle) {
  return muscle.burst_reserve * muscle.activation_cap;
}

/// Builds the muscle's four curves from its parameter sets and records those sets in
/// curves.built_* (finalize_eye_model calls it when they changed). Throws std::invalid_argument
/// if a parameter set violates the curve constraints.
void build_muscle_curves(MuscleParameters& muscle);

/// The left eye as the mirror image of `right` (every point x -> -x, side = Left), finalized.
EyeModel mirror_eye_model(const EyeModel& right);

}  // namespace eyesim
