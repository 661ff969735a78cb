#include "eyesim/engine/orbital_tissue.hpp"

#include <algorithm>
#include <cmath>

namespace eyesim {

double compute_tissue_torque(const OrbitalTissueParameters& p, double e) {
  return p.k_linear * e + p.k_cubic * e * e * e;
}

Vec3 compute_tissue_damping_torque(const EyeModel& eye, const FickAngles& q, const Vec3& w) {
  if (eye.tissue.law == TissueLaw::RotationAxis) return -eye.tissue.viscosity * w;
  const Mat3 J = compute_angular_velocity_jacobian(eye.side, q);
  const Vec3 qdot = J.inverse() * w;
  return -eye.tissue.viscosity * J.transpose().inverse() * qdot;
}

namespace {
// U = Σ k1·q²/2 + k3·q⁴/4 per Fick angle; torque τ = −J⁻ᵀ·∂U/∂q. The rotation angle is still
// reported (from the quaternion scalar, as in the isotropic law).
void fick_coordinate_tissue(const EyeModel& eye, const FickAngles& q, OrbitalTissueLoad& out) {
  const double k1 = eye.tissue.k_linear, k3 = eye.tissue.k_cubic;
  const Vec3 qv(q.h, q.v, q.t);
  out.potential = 0;
  for (int k = 0; k < 3; ++k) {
    const double x = qv[k];
    out.potential += 0.5 * k1 * x * x + 0.25 * k3 * x * x * x * x;
    out.dU_dq[k] = k1 * x + k3 * x * x * x;
    out.d2U_dq2(k, k) = k1 + 3 * k3 * x * x;
  }
  const Mat3 J = compute_angular_velocity_jacobian(eye.side, q);
  out.torque_O = -(J.transpose().inverse() * out.dU_dq);
  out.torque_magnitude = out.torque_O.norm();
  const double w = std::cos(0.5 * q.h) * std::cos(0.5 * q.v) * std::cos(0.5 * q.t) +
                   std::sin(0.5 * q.h) * std::sin(0.5 * q.v) * std::sin(0.5 * q.t);
  out.angle = 2 * std::acos(std::clamp(std::abs(w), 0.0, 1.0));
}
}  // namespace

OrbitalTissueLoad compute_orbital_tissue(const EyeModel& eye, const FickAngles& q, const Mat3& R) {
  OrbitalTissueLoad out;
  if (eye.tissue.law == TissueLaw::FickCoordinates) {
    fick_coordinate_tissue(eye, q, out);
    return out;
  }
  const double ca = std::cos(0.5 * q.h), sa = std::sin(0.5 * q.h);
  const double cb = std::cos(0.5 * q.v), sb = std::sin(0.5 * q.v);
  const double cg = std::cos(0.5 * q.t), sg = std::sin(0.5 * q.t);
  // Quaternion scalar part of R_OE and its derivatives in (h, v, t).
  const double w = std::clamp(ca * cb * cg + sa * sb * sg, -1.0, 1.0);
  const Vec3 w_q(0.5 * (-sa * cb * cg + ca * sb * sg), 0.5 * (-ca * sb * cg + sa * cb * sg),
                 0.5 * (-ca * cb * sg + sa * sb * cg));
  Mat3 w_qq;
  const double w_hv = 0.25 * (sa * sb * cg + ca * cb * sg);
  const double w_ht = 0.25 * (sa * cb * sg + ca * sb * cg);
  const double w_vt = 0.25 * (ca * sb * sg + sa * cb * cg);
  w_qq << -0.25 * w, w_hv, w_ht, w_hv, -0.25 * w, w_vt, w_ht, w_vt, -0.25 * w;

  // f(w) = acos(w)² = e²/4, smooth at w = 1. x = e/2, taken from atan2 of the quaternion's
  // vector norm and w: acos(w) would lose half the digits at small angles.
  const double qx = ca * sb * cg + sa * cb * sg, qy = sa * sb * cg - ca * cb * sg;
  const double qz = sa * cb * cg - ca * sb * sg;
  const double x = std::atan2(std::sqrt(qx * qx + qy * qy + qz * qz), std::abs(w));
  double x_over_sin, g2;  // x/sin x and (sin x - x cos x)/sin³x
  if (x < 1e-3) {
    x_over_sin = 1 + x * x / 6;
    g2 = 1.0 / 3.0 + 2.0 * x * x / 15.0;
  } else {
    const double sx = std::sin(x);
    x_over_sin = x / sx;
    g2 = (sx - x * std::cos(x)) / (sx * sx * sx);
  }
  const double f = x * x;
  const double f_w = -2 * x_over_sin * (w < 0 ? -1.0 : 1.0);
  const double f_ww = 2 * g2;
  // U = 2·k1·f + 4·k3·f²  (e² = 4f).
  const double k1 = eye.tissue.k_linear, k3 = eye.tissue.k_cubic;
  const double U_f = 2 * k1 + 8 * k3 * f;
  const double U_ff = 8 * k3;

  out.angle = 2 * x;
  out.torque_magnitude = compute_tissue_torque(eye.tissue, out.angle);
  out.potential = 2 * k1 * f + 4 * k3 * f * f;
  out.dU_dq = U_f * f_w * w_q;
  out.d2U_dq2 = (U_ff * f_w * f_w + U_f * f_ww) * (w_q * w_q.transpose()) + U_f * f_w * w_qq;

  // Torque vector: -P(e)·axis. The axis is the quaternion's vector part, normalised.
  if (out.angle > 0) {
    const Vec3 v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    if (v.norm() > 0) out.torque_O = -out.torque_magnitude * v.normalized();
  }
  return out;
}

}  // namespace eyesim
