// The anatomy view (anatomy_view.hpp): an orbiting camera around the globes, drawn with the
// thread's OSMesa context (gl_context.hpp) like the eye cameras.
#include "eyesim/render/anatomy_view.hpp"

#include <cmath>
#include <stdexcept>

#include "anatomy_mesh.hpp"
#include "eyesim/engine/errors.hpp"
#include "gl_context.hpp"

namespace eyesim::render {
namespace {

constexpr double kNearClip = 0.005;  // m
constexpr Color kBackground{0.16, 0.17, 0.2};

// Camera position [m, H] and its right, up and viewing (forward) axes in H.
struct CameraFrame {
  Vec3 position, right, up, forward;
};

CameraFrame camera_frame(const AnatomyCamera& c) {
  const double ca = std::cos(c.azimuth), sa = std::sin(c.azimuth), ce = std::cos(c.elevation), se = std::sin(c.elevation);
  const Vec3 d(sa * ce, ca * ce, se);         // from the centre towards the camera
  const Vec3 up(-sa * se, -ca * se, ce);      // ∂d/∂el: increasing elevation
  CameraFrame f;
  f.position = c.p_HCentre + c.distance * d;
  f.forward = -d;
  f.up = up;
  f.right = f.forward.cross(up);
  return f;
}

void check_options(const AnatomyOptions& o) {
  if (o.width < 1 || o.width > 4096) throw InputError("width", "must be in [1, 4096] pixels, got " + std::to_string(o.width));
  if (o.height < 1 || o.height > 4096) throw InputError("height", "must be in [1, 4096] pixels, got " + std::to_string(o.height));
  require_in_range(o.camera.distance, 0.03, 2.0, "camera/distance");
  require_in_range(o.camera.vertical_fov, units::deg_to_rad(1), units::deg_to_rad(150), "camera/vertical_fov");
  if (!std::isfinite(o.camera.azimuth) || !std::isfinite(o.camera.elevation) || !o.camera.p_HCentre.allFinite())
    throw InputError("camera", "angles and centre must be finite");
}

void check_eye(const AnatomyEye& e, int index) {
  constexpr double kRotationTolerance = 1e-6;  // as render_eye_views
  const Mat3& R = e.R_OE;
  if (!e.model) throw std::invalid_argument("render_anatomy_view: eye " + std::to_string(index) + " has no model");
  if (!e.p_HEye.allFinite() || !R.allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > kRotationTolerance ||
      R.determinant() < 0)
    throw std::invalid_argument("render_anatomy_view: eye " + std::to_string(index) + " (R_OE) is not a rotation");
}

Eigen::Matrix4f view_projection(const AnatomyOptions& o) {
  const CameraFrame f = camera_frame(o.camera);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = f.right.transpose();
  V.block<1, 3>(1, 0) = f.up.transpose();
  V.block<1, 3>(2, 0) = -f.forward.transpose();
  V.block<3, 1>(0, 3) = -V.block<3, 3>(0, 0) * f.position;
  const double ty = std::tan(o.camera.vertical_fov / 2), tx = ty * o.width / o.height;
  const double n = kNearClip, fa = o.camera.distance + 1.0;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 1 / tx;
  P(1, 1) = 1 / ty;
  P(2, 2) = -(fa + n) / (fa - n);
  P(2, 3) = -2 * fa * n / (fa - n);
  P(3, 2) = -1;
  return (P * V).cast<float>();
}

}  // namespace

std::optional<std::array<double, 2>> project_anatomy_point(const AnatomyOptions& o, const Vec3& p_H) {
  const CameraFrame f = camera_frame(o.camera);
  const Vec3 q = p_H - f.position;
  const double Z = f.forward.dot(q);
  if (!(Z > 0)) return std::nullopt;
  const double ty = std::tan(o.camera.vertical_fov / 2), tx = ty * o.width / o.height;
  return std::array<double, 2>{o.width / 2.0 * (1 + f.right.dot(q) / (Z * tx)), o.height / 2.0 * (1 - f.up.dot(q) / (Z * ty))};
}

namespace {

// Draws the anatomy into the thread's context; the framebuffer holds the picture afterwards.
void check_request(const std::array<AnatomyEye, 2>& eyes, const AnatomyOptions& options) {
  check_options(options);
  check_eye(eyes[0], 0);
  check_eye(eyes[1], 1);
}

// Draws into gl; the request must have passed check_request.
void draw_anatomy(detail::GlContext& gl, const std::array<AnatomyEye, 2>& eyes, const AnatomyOptions& options) {
  const CameraFrame f = camera_frame(options.camera);
  Scene lighting;
  lighting.background = kBackground;
  // A key light from behind the camera, above and to its left.
  lighting.light.direction = -(-f.forward + 0.6 * f.up - 0.4 * f.right).normalized();
  lighting.light.ambient = 0.3;
  gl.make_current(options.width, options.height);
  detail::Mesh& mesh = gl.scratch_mesh();
  detail::build_anatomy_mesh(eyes, options.color_by_tension, mesh);
  gl.upload(mesh);
  gl.draw(lighting, view_projection(options), f.position, mesh);
}

}  // namespace

Image render_anatomy_view(const std::array<AnatomyEye, 2>& eyes, const AnatomyOptions& options) {
  check_request(eyes, options);
  const detail::GlContextLease gl;
  draw_anatomy(*gl, eyes, options);
  return gl->read_image();
}

std::string render_anatomy_png(const std::array<AnatomyEye, 2>& eyes, const AnatomyOptions& options) {
  check_request(eyes, options);
  const detail::GlContextLease gl;
  draw_anatomy(*gl, eyes, options);
  return gl->encode_png();
}

}  // namespace eyesim::render
