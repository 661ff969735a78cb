#pragma once
/// Frames, eye sides, Fick angles, gaze directions and Listing's law (DESIGN.md §2,
/// docs/model.md §Frames).
///
/// Frames (monogram names as in STYLE.md §3):
///  - H, head: origin midway between the globe centres, x = patient's right, y = forward, z = up.
///  - O, orbit of one eye: head-fixed, origin at that globe's centre, axes parallel to H. For the
///    right eye O is exactly the seed's Table 1 frame (x temporal, y anterior, z superior). For the
///    left eye O keeps H's axes (so it stays right-handed and x points nasally); the left eye's
///    geometry is the mirror image x -> -x of the right's (mirror_to_left), done once by the loader.
///  - E, eye: fixed in the globe; E = O in primary position. R_OE is the eye's orientation.
///
/// Anatomical Fick angles (same meaning for both eyes, radians):
///  h = +adduction / -abduction, about the head-fixed vertical axis, applied first;
///  v = +elevation / -depression, about the eye-carried horizontal axis, second;
///  t = +intorsion / -extorsion, about the line of sight, last.
/// Right eye: R_OE = Rz(h)·Rx(v)·Ry(-t). Left eye: R_OE = S·Rz(h)·Rx(v)·Ry(-t)·S with
/// S = diag(-1, 1, 1), i.e. Rz(-h)·Rx(v)·Ry(t). Singular (gimbal lock) only at v = ±90°.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string_view>
#include <optional>

namespace eyesim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

enum class Side { Right, Left };
constexpr std::string_view side_name(Side s) { return s == Side::Right ? "right" : "left"; }
/// "right" or "left" (lower case), nullopt otherwise.
std::optional<Side> side_from_name(std::string_view name);
constexpr Side other_side(Side s) { return s == Side::Right ? Side::Left : Side::Right; }

/// Anatomical Fick angles [rad]; see the file comment for signs and order.
struct FickAngles {
  double h = 0;  ///< +adduction
  double v = 0;  ///< +elevation
  double t = 0;  ///< +intorsion
};

/// Gaze direction of a line of sight in H as Fick-style angles [rad]:
/// d = (sin az·cos el, cos az·cos el, sin el); az = +patient's right, el = +up.
struct GazeDirection {
  double az = 0;
  double el = 0;
};

/// Mirror of a point or free vector between the right eye's O frame and the left eye's O frame:
/// (x, y, z) -> (-x, y, z). Its own inverse. A reflection, never a rotation (det = -1).
inline Vec3 mirror_to_left(const Vec3& p_O) { return {-p_O.x(), p_O.y(), p_O.z()}; }

/// R_OE for anatomical Fick angles on eye `side` (file comment). Exact, no normalisation needed.
Mat3 compute_R_OE(Side side, const FickAngles& q);

/// Anatomical Fick angles of the orientation R_OE of eye `side`: h, t in (-pi, pi],
/// v in [-pi/2, pi/2]. R_OE must be a rotation; at v = ±90° h and t are not unique (h + t is).
FickAngles compute_fick_angles(Side side, const Mat3& R_OE);

/// R_OE and its first and second partial derivatives with respect to q = (h, v, t), all in O.
/// Used by the path and tissue Jacobians; computed from one set of sines and cosines.
struct OrientationJet {
  Mat3 R;                 ///< R_OE
  Mat3 dR[3];             ///< dR/dq_k, k = h, v, t
  Mat3 d2R[3][3];         ///< d2R/dq_j dq_k (symmetric in j, k); filled only if requested
};
/// Fills `jet` for eye `side` at q; second derivatives only when `second_order` is true.
void compute_orientation_jet(Side side, const FickAngles& q, bool second_order, OrientationJet& jet);

/// Angular-velocity directions w_k (in O) such that dR_OE/dq_k = [w_k×]·R_OE; the columns of the
/// 3×3 matrix J with w_OE_O = J·q̇. Right eye: J = [z, Rz(h)·x, -Rz(h)Rx(v)·y].
Mat3 compute_angular_velocity_jacobian(Side side, const FickAngles& q);

/// Direction of the line of sight (E's y axis) in H / O axes, and its Fick-style angles.
Vec3 compute_line_of_sight(const Mat3& R_OE);
GazeDirection compute_gaze_direction(const Mat3& R_OE);
/// Unit vector in H for gaze angles (az, el).
Vec3 compute_gaze_vector(const GazeDirection& gaze);

/// Anatomical horizontal Fick angle h of eye `side` looking towards head-frame azimuth az:
/// right eye h = -az, left eye h = +az (adduction is towards the nose). Elevation v = el.
FickAngles fick_from_gaze(Side side, const GazeDirection& gaze, double torsion);
GazeDirection gaze_from_fick(Side side, const FickAngles& q);

/// Fick torsion of the Listing's-law orientation with horizontal h and vertical v [rad]:
/// the rotation from primary position has no component along the primary line of sight, which
/// for R = Rz(h)Rx(v)Ry(-t) gives tan(t/2) = tan(h/2)·tan(v/2) (docs/model.md §Listing).
/// Example: h = 30° (adduction), v = 30° gives t = +8.21° (intorsion).
double compute_listing_torsion(double h, double v);

/// The Listing's-law pose with the given horizontal and vertical Fick angles.
FickAngles compute_listing_pose(double h, double v);

/// Rotation angle [rad, in [0, pi]] of R_OE away from primary position (the angle of its
/// axis-angle form); also the eccentricity e of the orbital-tissue law.
double compute_rotation_angle(const Mat3& R_OE);

}  // namespace eyesim
