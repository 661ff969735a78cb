#include "eyesim/engine/frames.hpp"

#include <cmath>

#include <algorithm>

namespace eyesim {
namespace {

// Elementary rotations about x, y, z by angle a, and their first and second derivatives in a.
// order 0 = R(a), 1 = dR/da, 2 = d2R/da2.
Mat3 rot_x(double c, double s, int order) {
  Mat3 m;
  switch (order) {
    case 0: m << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: m << 0, 0, 0, 0, -s, -c, 0, c, -s; break;
    default: m << 0, 0, 0, 0, -c, s, 0, -s, -c; break;
  }
  return m;
}
Mat3 rot_y(double c, double s, int order) {
  Mat3 m;
  switch (order) {
    case 0: m << c, 0, s, 0, 1, 0, -s, 0, c; break;
    case 1: m << -s, 0, c, 0, 0, 0, -c, 0, -s; break;
    default: m << -c, 0, -s, 0, 0, 0, s, 0, -c; break;
  }
  return m;
}
Mat3 rot_z(double c, double s, int order) {
  Mat3 m;
  switch (order) {
    case 0: m << c, -s, 0, s, c, 0, 0, 0, 1; break;
    case 1: m << -s, -c, 0, c, -s, 0, 0, 0, 0; break;
    default: m << -c, s, 0, -s, -c, 0, 0, 0, 0; break;
  }
  return m;
}

// S·M·S with S = diag(-1, 1, 1): conjugation by the left/right mirror.
Mat3 mirror_conjugate(const Mat3& m) {
  Mat3 r = m;
  r(0, 1) = -r(0, 1);
  r(0, 2) = -r(0, 2);
  r(1, 0) = -r(1, 0);
  r(2, 0) = -r(2, 0);
  return r;
}

// The three canonical (right-eye) factors A = Rz(h), B = Rx(v), C = Ry(-t) with derivatives.
struct Factors {
  Mat3 A[3], B[3], C[3];
};
void compute_factors(const FickAngles& q, int max_order, Factors& f) {
  const double ch = std::cos(q.h), sh = std::sin(q.h);
  const double cv = std::cos(q.v), sv = std::sin(q.v);
  const double ct = std::cos(q.t), st = std::sin(q.t);
  for (int k = 0; k <= max_order; ++k) {
    f.A[k] = rot_z(ch, sh, k);
    f.B[k] = rot_x(cv, sv, k);
    // C(t) = Ry(-t): d/dt brings a factor -1 per derivative.
    f.C[k] = rot_y(ct, -st, k) * (k == 1 ? -1.0 : 1.0);
  }
}

}  // namespace

std::optional<Side> side_from_name(std::string_view name) {
  if (name == "right") return Side::Right;
  if (name == "left") return Side::Left;
  return std::nullopt;
}

Mat3 compute_R_OE(Side side, const FickAngles& q) {
  Factors f;
  compute_factors(q, 0, f);
  const Mat3 R = f.A[0] * f.B[0] * f.C[0];
  return side == Side::Right ? R : mirror_conjugate(R);
}

FickAngles compute_fick_angles(Side side, const Mat3& R_OE) {
  const Mat3 R = side == Side::Right ? R_OE : mirror_conjugate(R_OE);
  // Column y of R = line of sight = (-sin h cos v, cos h cos v, sin v);
  // row z of R = (cos v sin t, sin v, cos v cos t).
  FickAngles q;
  q.v = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  q.h = std::atan2(-R(0, 1), R(1, 1));
  q.t = std::atan2(R(2, 0), R(2, 2));
  return q;
}

void compute_orientation_jet(Side side, const FickAngles& q, bool second_order,
                             OrientationJet& jet) {
  Factors f;
  compute_factors(q, second_order ? 2 : 1, f);
  const Mat3 AB = f.A[0] * f.B[0];
  const Mat3 BC = f.B[0] * f.C[0];
  jet.R = AB * f.C[0];
  jet.dR[0] = f.A[1] * BC;
  jet.dR[1] = f.A[0] * f.B[1] * f.C[0];
  jet.dR[2] = AB * f.C[1];
  if (second_order) {
    jet.d2R[0][0] = f.A[2] * BC;
    jet.d2R[1][1] = f.A[0] * f.B[2] * f.C[0];
    jet.d2R[2][2] = AB * f.C[2];
    jet.d2R[0][1] = jet.d2R[1][0] = f.A[1] * f.B[1] * f.C[0];
    jet.d2R[0][2] = jet.d2R[2][0] = f.A[1] * f.B[0] * f.C[1];
    jet.d2R[1][2] = jet.d2R[2][1] = f.A[0] * f.B[1] * f.C[1];
  }
  if (side == Side::Left) {
    jet.R = mirror_conjugate(jet.R);
    for (auto& m : jet.dR) m = mirror_conjugate(m);
    if (second_order)
      for (auto& row : jet.d2R)
        for (auto& m : row) m = mirror_conjugate(m);
  }
}

Mat3 compute_angular_velocity_jacobian(Side side, const FickAngles& q) {
  const Mat3 A = rot_z(std::cos(q.h), std::sin(q.h), 0);
  const Mat3 AB = A * rot_x(std::cos(q.v), std::sin(q.v), 0);
  Mat3 J;
  J.col(0) = Vec3::UnitZ();
  J.col(1) = A.col(0);
  J.col(2) = -AB.col(1);
  if (side == Side::Left) {
    // Angular velocity is a pseudovector: under the mirror S it maps to -S·w.
    for (int k = 0; k < 3; ++k) J.col(k) = -mirror_to_left(J.col(k));
  }
  return J;
}

Vec3 compute_line_of_sight(const Mat3& R_OE) { return R_OE.col(1); }

GazeDirection compute_gaze_direction(const Mat3& R_OE) {
  const Vec3 d = compute_line_of_sight(R_OE);
  return {std::atan2(d.x(), d.y()), std::asin(std::clamp(d.z(), -1.0, 1.0))};
}

Vec3 compute_gaze_vector(const GazeDirection& g) {
  return {std::sin(g.az) * std::cos(g.el), std::cos(g.az) * std::cos(g.el), std::sin(g.el)};
}

FickAngles fick_from_gaze(Side side, const GazeDirection& gaze, double torsion) {
  return {side == Side::Right ? -gaze.az : gaze.az, gaze.el, torsion};
}

GazeDirection gaze_from_fick(Side side, const FickAngles& q) {
  return {side == Side::Right ? -q.h : q.h, q.v};
}

double compute_listing_torsion(double h, double v) {
  return 2.0 * std::atan(std::tan(0.5 * h) * std::tan(0.5 * v));
}

FickAngles compute_listing_pose(double h, double v) { return {h, v, compute_listing_torsion(h, v)}; }

double compute_rotation_angle(const Mat3& R_OE) {
  // Robust for small and large angles: angle = atan2(|axis·sin|, cos).
  const double c = 0.5 * (R_OE.trace() - 1.0);
  const Vec3 s2(R_OE(2, 1) - R_OE(1, 2), R_OE(0, 2) - R_OE(2, 0), R_OE(1, 0) - R_OE(0, 1));
  return std::atan2(0.5 * s2.norm(), c);
}

}  // namespace eyesim
