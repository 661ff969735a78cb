// Eye-camera rendering with OSMesa (docs/render.md). The only file with GL calls besides
// gl_context.cpp; every GL symbol resolves into libOSMesa (never libGL, debian-deps.md §3c).
#include "eyesim/render/eye_views.hpp"

#include <cmath>
#include <stdexcept>

#include "eyesim/engine/errors.hpp"
#include "gl_context.hpp"
#include "mesh.hpp"

namespace eyesim::render {

EyeCameraPose compute_eye_camera_pose(const OculomotorModel& model, Side side, const Mat3& R_OE) {
  // O has H's axes for both eyes (frames.hpp), so E in H axes is R_OE itself.
  return EyeCameraPose{model.p_HEye(side), R_OE};
}

EyeCameraPose compute_eye_camera_pose(const Vec3& p_HEye, Side side, const FickAngles& q) {
  return EyeCameraPose{p_HEye, compute_R_OE(side, q)};
}

namespace {

void check_options(const RenderOptions& o) {
  if (o.width < 1 || o.width > 4096) throw InputError("width", "must be in [1, 4096] pixels, got " + std::to_string(o.width));
  if (o.height < 1 || o.height > 4096) throw InputError("height", "must be in [1, 4096] pixels, got " + std::to_string(o.height));
  require_in_range(o.horizontal_fov, 1e-3, 3.1, "horizontal_fov");
  if (!(o.near_clip > 0 && std::isfinite(o.near_clip))) throw InputError("near_clip", "must be > 0");
  if (!(o.far_clip > o.near_clip && std::isfinite(o.far_clip))) throw InputError("far_clip", "must be > near_clip");
}

void check_pose(const EyeCameraPose& p, int index) {
  constexpr double kRotationTolerance = 1e-6;  // orthonormality of R_HE; compute_R_OE is exact to ~1e-15
  const Mat3& R = p.R_HE;
  if (!p.p_HEye.allFinite() || !R.allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > kRotationTolerance ||
      R.determinant() < 0)
    throw std::invalid_argument("render_eye_views: pose " + std::to_string(index) + " (R_HE) is not a rotation");
}

// OpenGL view matrix of a camera at p looking along los with image up `up` (camera x = right,
// y = up, z = -los), and a symmetric perspective projection.
Eigen::Matrix4f view_projection(const EyeCameraPose& pose, const RenderOptions& o) {
  const Vec3 los = pose.R_HE.col(1), up = pose.R_HE.col(2);
  const Vec3 right = los.cross(up);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = right.transpose();
  V.block<1, 3>(1, 0) = up.transpose();
  V.block<1, 3>(2, 0) = -los.transpose();
  V.block<3, 1>(0, 3) = -V.block<3, 3>(0, 0) * pose.p_HEye;
  const double aspect = static_cast<double>(o.width) / o.height;
  const double tx = std::tan(o.horizontal_fov / 2), ty = tx / aspect;
  const double n = o.near_clip, f = o.far_clip;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 1 / tx;
  P(1, 1) = 1 / ty;
  P(2, 2) = -(f + n) / (f - n);
  P(2, 3) = -2 * f * n / (f - n);
  P(3, 2) = -1;
  return (P * V).cast<float>();
}

}  // namespace

std::array<Image, 2> render_eye_views(const Scene& scene, const std::array<EyeCameraPose, 2>& poses,
                                      const RenderOptions& options) {
  check_options(options);
  check_pose(poses[0], 0);
  check_pose(poses[1], 1);
  const detail::GlContextLease lease;
  detail::GlContext& gl = *lease;
  gl.make_current(options.width, options.height);
  detail::Mesh& mesh = gl.scratch_mesh();
  detail::build_scene_mesh(scene, mesh);
  gl.upload(mesh);
  std::array<Image, 2> out;
  for (int eye = 0; eye < 2; ++eye) {
    gl.draw(scene, view_projection(poses[eye], options), poses[eye].p_HEye, mesh);
    out[eye] = gl.read_image(options.depth, options.near_clip, options.far_clip);
  }
  return out;
}

}  // namespace eyesim::render
