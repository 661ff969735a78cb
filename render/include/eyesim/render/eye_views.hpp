#pragma once
/// Off-screen rendering of what each eye sees (docs/render.md §Eye cameras), with OSMesa
/// (Mesa's llvmpipe, CPU only). No GL header is included here: callers see plain structs.
///
/// Threads: each thread renders with its own OSMesa context, created on the thread's first call
/// and reused for every later frame (the framebuffer is reallocated only when the image size
/// changes), destroyed when the thread ends. Calls from many threads run in parallel and share
/// nothing but the const Scene.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "eyesim/engine/eye_model.hpp"
#include "eyesim/engine/frames.hpp"
#include "eyesim/render/scene.hpp"

namespace eyesim::render {

/// What the GL driver of the renderer's contexts is.
struct DriverInfo {
  std::string gl_version;    ///< GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string gl_renderer;   ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string gl_vendor;     ///< GL_VENDOR
  std::string glsl_version;  ///< GL_SHADING_LANGUAGE_VERSION
  bool core_profile = false; ///< true when OSMesaCreateContextAttribs gave a core-profile context
};

/// The driver of a context of the renderer's pool (creating one if none exists; with
/// EYESIM_GL_CONTEXT=legacy one of the legacy contexts). Throws std::runtime_error if OSMesa cannot
/// create any context (no usable Mesa on the machine).
DriverInfo render_driver_info();

/// How many GL contexts the process has created. Renders share a pool of contexts: a frame leases a
/// free one, so the count is the most frames ever drawn at the same time (plus one per kind when
/// EYESIM_GL_CONTEXT switches between core and legacy), not the number of threads that rendered.
int render_context_count();

/// An 8-bit RGB image, rows top first (row 0 is the top of the picture), no padding:
/// pixel (x, y) is rgb[3·(y·width + x) + c]. `depth` is empty unless RenderOptions::depth was
/// set; then depth[y·width + x] is the distance [m] of the surface seen at that pixel along the
/// camera's optical axis (the line of sight; not the ray length), +infinity where only
/// background is seen. 24-bit depth buffer: resolution ≈ z²/(near_clip·2²⁴), 6 µm at 1 m.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<float> depth;
};

/// One eye camera: a pinhole at the globe centre p_HEye [m, H] whose optical axis is the eye's
/// line of sight and whose image up is the globe's own up axis.
/// R_HE: the eye frame E in H axes — column 1 the line of sight, column 2 the globe's up
/// (superior) axis, column 0 = column 1 × column 2 (the image's right). For both eyes the O frame
/// has H's axes (frames.hpp), so R_HE is the eye's R_OE as compute_R_OE returns it.
struct EyeCameraPose {
  Vec3 p_HEye{0, 0, 0};
  Mat3 R_HE = Mat3::Identity();
};

/// The camera of eye `side` of `model` at orientation R_OE (frames.hpp; for the left eye the
/// mirrored rotation compute_R_OE(Side::Left, …) returns): centre model.p_HEye(side), axes R_OE.
EyeCameraPose compute_eye_camera_pose(const OculomotorModel& model, Side side, const Mat3& R_OE);
/// The same from a globe centre [m, H] and anatomical Fick angles [rad] of eye `side`.
EyeCameraPose compute_eye_camera_pose(const Vec3& p_HEye, Side side, const FickAngles& q);

struct RenderOptions {
  int width = 320;    ///< pixels, in [1, 4096]
  int height = 240;   ///< pixels, in [1, 4096]
  double horizontal_fov = 1.0471975511965976;  ///< full horizontal field of view [rad], in [0.001, 3.1]; default 60°
  double near_clip = 0.01;  ///< [m] nearest distance drawn
  double far_clip = 100;    ///< [m] farthest distance drawn
  bool depth = false;       ///< also return Image::depth
};

/// Both eyes' images of `scene`: index 0 the right eye, 1 the left (Side order). A pinhole
/// projection with the principal point at the image centre (continuous coordinate width/2,
/// height/2, pixel centres at i + 0.5) and square pixels: a point at angle α right of the optical
/// axis lands f·tan α right of centre, f = (width/2)/tan(horizontal_fov/2) pixels. No
/// anti-aliasing, so an unlit object keeps its exact colour. Throws InputError naming the
/// option ("width", "horizontal_fov", …) for bad options, std::invalid_argument for a pose whose
/// R_HE is not a rotation, std::runtime_error if no GL context can be made.
/// Rebuilds the scene's triangles on every call (≈ 80 µs for the room), so a Scene may change
/// between frames. Cost: ≈ 4–5 ms per pair at 320×240, 8–11 ms at 640×480 on llvmpipe
/// (docs/benchmarks.md §Rendering (issue 13)).
std::array<Image, 2> render_eye_views(const Scene& scene, const std::array<EyeCameraPose, 2>& poses,
                                      const RenderOptions& options = {});

}  // namespace eyesim::render
