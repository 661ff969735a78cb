#pragma once
/// Passive orbital tissue (seed eq. 3, with the cubic term; docs/model.md §Orbital tissue).
/// TissueLaw::RotationAxis: restoring torque of magnitude P(e) = k_linear·e + k_cubic·e³ about the
/// axis of the rotation R_OE (e = its angle), pointing back to primary position. It is
/// conservative, with potential U = k_linear·e²/2 + k_cubic·e⁴/4; statics uses U's gradient and
/// Hessian in Fick angles, which are smooth through primary position because e² is (computed via
/// the quaternion scalar w = cos(e/2) = cos(h/2)cos(v/2)cos(t/2) + sin(h/2)sin(v/2)sin(t/2), the
/// same for both eyes).
/// TissueLaw::FickCoordinates: U = Σ_k k_linear·q_k²/2 + k_cubic·q_k⁴/4 over the Fick angles; the
/// generalized force −∂U/∂q becomes the torque τ = −J⁻ᵀ·∂U/∂q (J: ω = J·q̇, so τ·ω = Q·q̇).
#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// Tissue load at one pose. Filled by compute_orbital_tissue().
struct OrbitalTissueLoad {
  double angle = 0;                ///< e [rad], rotation angle from primary position
  double torque_magnitude = 0;     ///< P(e) [N·m]
  Vec3 torque_O = Vec3::Zero();    ///< restoring torque on the globe [N·m], in O
  double potential = 0;            ///< U [J]
  Vec3 dU_dq = Vec3::Zero();       ///< ∂U/∂(h, v, t) [N·m/rad] (minus the generalized force)
  Mat3 d2U_dq2 = Mat3::Zero();     ///< ∂²U/∂q² [N·m/rad²]
};

/// Tissue load of `eye` at pose q; R_OE must be compute_R_OE(eye.side, q) (passed in because
/// callers already have it). Pure; thread-safe.
OrbitalTissueLoad compute_orbital_tissue(const EyeModel& eye, const FickAngles& q, const Mat3& R_OE);
inline OrbitalTissueLoad compute_orbital_tissue(const EyeModel& eye, const FickAngles& q) {
  return compute_orbital_tissue(eye, q, compute_R_OE(eye.side, q));
}

/// Torque magnitude P(e) [N·m] at rotation angle e [rad] (the seed's P times the globe radius).
double compute_tissue_torque(const OrbitalTissueParameters& tissue, double e);

/// Viscous torque [N·m] in O for angular velocity w_OE_O [rad/s] at pose q (dynamics only):
/// −c·ω (RotationAxis) or −c·J⁻ᵀJ⁻¹·ω, the torque of the generalized force −c·q̇ (FickCoordinates).
Vec3 compute_tissue_damping_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w_OE_O);

}  // namespace eyesim
