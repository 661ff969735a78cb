// Eye cameras with real pixels (docs/render.md §Eye cameras): where a point lands in each eye's
// image, how torsion turns the image, the left/right mirror, memory over many frames.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <thread>
#include <vector>
#include <unistd.h>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/render/eye_views.hpp"
#include "eyesim/render/png.hpp"
#include "eyesim/render/scene.hpp"

namespace eyesim::render {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

// Centroid of the pixels of exactly `c` (an unlit object keeps its colour exactly), in continuous
// image coordinates: x right, y down, pixel (i, j) centred at (i + 0.5, j + 0.5).
struct Blob {
  double x = 0, y = 0;
  int count = 0;
  double angle_up = 0;  // orientation of the blob's major axis [rad], counter-clockwise with y up
};
std::optional<Blob> find_color(const Image& img, std::array<std::uint8_t, 3> c) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const auto* p = &img.rgb[3 * (static_cast<size_t>(j) * img.width + i)];
      if (p[0] != c[0] || p[1] != c[1] || p[2] != c[2]) continue;
      const double x = i + 0.5, y = j + 0.5;
      sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
      ++n;
    }
  if (n == 0) return std::nullopt;
  Blob b;
  b.count = n;
  b.x = sx / n;
  b.y = sy / n;
  const double cxx = sxx / n - b.x * b.x, cyy = syy / n - b.y * b.y, cxy = sxy / n - b.x * b.y;
  // Major axis of the covariance; image y points down, so flip its sign for "y up".
  b.angle_up = -0.5 * std::atan2(2 * cxy, cxx - cyy);
  return b;
}

constexpr std::array<std::uint8_t, 3> kMagenta{255, 0, 255};
constexpr std::array<std::uint8_t, 3> kGreen{0, 255, 0};
constexpr double kPixelTolerance = 1.0;  // px; the issue's geometric tolerance at 320×240

OculomotorModel default_model() { return load_builtin_model(default_model_name()); }

std::array<EyeCameraPose, 2> poses_for(const OculomotorModel& m, const FickAngles& right, const FickAngles& left) {
  return {compute_eye_camera_pose(m, Side::Right, compute_R_OE(Side::Right, right)),
          compute_eye_camera_pose(m, Side::Left, compute_R_OE(Side::Left, left))};
}

// Focal length in pixels of the pinhole (eye_views.hpp).
double focal_px(const RenderOptions& o) { return (o.width / 2.0) / std::tan(o.horizontal_fov / 2); }

// A vision scientist's first check: when both eyes fixate a target 50 cm straight ahead (each
// turned towards it, az = atan2(∓IPD/2, 0.5)), its image is at the fovea, the image centre, of
// both eyes.
TEST(EyeViews, FixatedTargetAt50cmLandsAtTheImageCentreOfBothEyes) {
  const OculomotorModel m = default_model();
  const double half_ipd = m.interpupillary_distance / 2;
  ASSERT_GT(half_ipd, 0.02);
  const Scene room = load_scene("room");
  ASSERT_TRUE(room.fixation_target);
  ASSERT_NEAR(room.fixation_target->position.y(), 0.5, 1e-12);
  const GazeDirection right_gaze{std::atan2(-half_ipd, 0.5), 0}, left_gaze{std::atan2(half_ipd, 0.5), 0};
  const auto poses = poses_for(m, fick_from_gaze(Side::Right, right_gaze, 0), fick_from_gaze(Side::Left, left_gaze, 0));
  RenderOptions o;  // 320×240
  const auto img = render_eye_views(room, poses, o);
  for (int eye = 0; eye < 2; ++eye) {
    SCOPED_TRACE(eye == 0 ? "right eye" : "left eye");
    ASSERT_EQ(img[eye].width, 320);
    ASSERT_EQ(img[eye].height, 240);
    const auto b = find_color(img[eye], kMagenta);
    ASSERT_TRUE(b) << "fixation target not visible";
    EXPECT_GT(b->count, 20);
    EXPECT_NEAR(b->x, 160, kPixelTolerance);
    EXPECT_NEAR(b->y, 120, kPixelTolerance);
  }
}

// Looking at infinity (both lines of sight parallel, straight ahead) the near target falls on
// non-corresponding points: left of centre in the right eye, right of centre in the left eye,
// each by f·(IPD/2)/0.5 pixels: the disparity the IPD predicts.
TEST(EyeViews, TargetSeenWithParallelEyesShowsTheDisparityOfTheIpd) {
  const OculomotorModel m = default_model();
  const double half_ipd = m.interpupillary_distance / 2;
  const auto poses = poses_for(m, {}, {});
  RenderOptions o;
  const auto img = render_eye_views(load_scene("room"), poses, o);
  const double offset = focal_px(o) * half_ipd / 0.5;
  ASSERT_GT(offset, 10);  // ≈ 17 px at 60° fov: well beyond the tolerance
  const auto r = find_color(img[0], kMagenta), l = find_color(img[1], kMagenta);
  ASSERT_TRUE(r && l);
  EXPECT_NEAR(r->x, 160 - offset, kPixelTolerance);
  EXPECT_NEAR(l->x, 160 + offset, kPixelTolerance);
  EXPECT_NEAR(r->y, 120, kPixelTolerance);
  EXPECT_NEAR(l->y, 120, kPixelTolerance);
  EXPECT_NEAR(l->x - r->x, 2 * offset, kPixelTolerance);
}

// Elevation and version move the image the way a pinhole predicts: looking 10° up and 10° right
// with the right eye, a target straight ahead at 1 m (in H) lands below-left of centre.
TEST(EyeViews, GazeAwayFromTheTargetMovesItsImageOppositeToTheGaze) {
  const OculomotorModel m = default_model();
  Scene s;
  s.fixation_target = FixationTarget{m.p_HEye(Side::Right) + Vec3(0, 1, 0), 0.004, {1, 0, 1}};
  const FickAngles q = fick_from_gaze(Side::Right, {deg_to_rad(10), 0}, 0);
  const auto img = render_eye_views(s, {compute_eye_camera_pose(m, Side::Right, compute_R_OE(Side::Right, q)),
                                        compute_eye_camera_pose(m, Side::Left, Mat3::Identity())});
  const auto b = find_color(img[0], kMagenta);
  ASSERT_TRUE(b);
  RenderOptions o;
  EXPECT_NEAR(b->x, 160 - focal_px(o) * std::tan(deg_to_rad(10)), kPixelTolerance);
  EXPECT_NEAR(b->y, 120, kPixelTolerance);
}

// Torsion turns the image: image up is the globe's own up. Intorsion of the right eye rolls its
// top towards the nose (the patient's left), so a horizontal line in the world appears turned
// clockwise by the torsion; in the left eye, counter-clockwise. Both eyes, both signs.
TEST(EyeViews, TorsionRotatesTheImageOfAHorizontalLineByTheTorsion) {
  constexpr double kAngleToleranceDeg = 0.5;  // the issue's tolerance
  const OculomotorModel m = default_model();
  for (const double t_deg : {10.0, -7.0}) {
    for (const Side side : {Side::Right, Side::Left}) {
      SCOPED_TRACE(std::string(side_name(side)) + " eye, torsion " + std::to_string(t_deg) + " deg");
      Scene s;
      SceneObject line;
      line.type = ShapeType::Box;
      line.box = Box{m.p_HEye(side) + Vec3(0, 1, 0), Vec3(0.8, 0.001, 0.004)};
      line.color = {0, 1, 0};
      line.unlit = true;
      s.objects.push_back(line);
      const FickAngles q{0, 0, deg_to_rad(t_deg)};
      std::array<EyeCameraPose, 2> poses = poses_for(m, {}, {});
      poses[side == Side::Right ? 0 : 1] = compute_eye_camera_pose(m, side, compute_R_OE(side, q));
      const auto img = render_eye_views(s, poses);
      const auto b = find_color(img[side == Side::Right ? 0 : 1], kGreen);
      ASSERT_TRUE(b);
      ASSERT_GT(b->count, 200);
      const double expected = side == Side::Right ? -t_deg : t_deg;
      EXPECT_NEAR(rad_to_deg(b->angle_up), expected, kAngleToleranceDeg);
      // Without torsion the same line is horizontal.
      const auto flat = find_color(render_eye_views(s, poses_for(m, {}, {}))[side == Side::Right ? 0 : 1], kGreen);
      ASSERT_TRUE(flat);
      EXPECT_NEAR(rad_to_deg(flat->angle_up), 0, kAngleToleranceDeg);
    }
  }
}

Scene mirrored(const Scene& s) {
  Scene out = s;
  const auto mx = [](Vec3 p) { return mirror_to_left(p); };
  for (SceneObject& o : out.objects) {
    o.box.center = mx(o.box.center);
    o.sphere.center = mx(o.sphere.center);
  }
  if (out.fixation_target) out.fixation_target->position = mx(out.fixation_target->position);
  out.light.direction = mx(out.light.direction);
  return out;
}

// The left eye is the mirror of the right (DESIGN.md §2): the left eye at anatomical Fick angles
// q looking at the mirror image of a scene sees the left-right flip of what the right eye at the
// same q sees of the scene itself.
TEST(EyeViews, LeftEyeViewIsTheMirrorOfTheRightEyeView) {
  const OculomotorModel m = default_model();
  Scene s;
  s.background = {0.2, 0.2, 0.2};
  const auto add = [&](ShapeType type, Vec3 c, Color col, bool unlit) {
    SceneObject o;
    o.type = type;
    o.box = Box{c, Vec3(0.08, 0.05, 0.12)};
    o.sphere = Sphere{c, 0.04};
    o.color = col;
    o.unlit = unlit;
    s.objects.push_back(o);
  };
  add(ShapeType::Sphere, {0.15, 0.8, 0.1}, {0, 1, 0}, true);
  add(ShapeType::Box, {-0.25, 1.0, -0.05}, {1, 1, 0}, true);
  add(ShapeType::Sphere, {-0.05, 0.7, -0.15}, {0.8, 0.3, 0.2}, false);
  s.fixation_target = FixationTarget{{0.05, 0.6, 0.05}, 0.01, {1, 0, 1}};
  const FickAngles q{deg_to_rad(12), deg_to_rad(6), deg_to_rad(4)};
  const auto right = render_eye_views(s, poses_for(m, q, {}))[0];
  const auto left = render_eye_views(mirrored(s), poses_for(m, {}, q))[1];
  for (const auto& c : {kMagenta, kGreen, std::array<std::uint8_t, 3>{255, 255, 0}}) {
    const auto br = find_color(right, c), bl = find_color(left, c);
    ASSERT_TRUE(br && bl);
    EXPECT_NEAR(bl->x, right.width - br->x, 0.5);
    EXPECT_NEAR(bl->y, br->y, 0.5);
    EXPECT_NEAR(bl->count, br->count, 0.05 * br->count + 3);
  }
  // Pixel by pixel: only rasterisation of edges may differ.
  int differ = 0;
  for (int j = 0; j < right.height; ++j)
    for (int i = 0; i < right.width; ++i)
      for (int k = 0; k < 3; ++k)
        if (std::abs(int(right.rgb[3 * (j * right.width + i) + k]) - int(left.rgb[3 * (j * left.width + (left.width - 1 - i)) + k])) > 2) {
          ++differ;
          break;
        }
  EXPECT_LT(differ, right.width * right.height / 100);
}

// Image size and field of view are options; bad ones name the option.
TEST(EyeViews, OptionsSetSizeAndBadOptionsNameTheOption) {
  const OculomotorModel m = default_model();
  RenderOptions o;
  o.width = 64;
  o.height = 48;
  const auto img = render_eye_views(load_scene("checkerboard-wall"), poses_for(m, {}, {}), o);
  EXPECT_EQ(img[1].width, 64);
  EXPECT_EQ(img[1].rgb.size(), 64u * 48u * 3u);
  o.width = 0;
  try {
    render_eye_views(Scene{}, poses_for(m, {}, {}), o);
    FAIL() << "width 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "width");
  }
  o.width = 64;
  o.horizontal_fov = 4;
  EXPECT_THROW(render_eye_views(Scene{}, poses_for(m, {}, {}), o), InputError);
  auto bad = poses_for(m, {}, {});
  bad[1].R_HE(0, 0) = 2;
  EXPECT_THROW(render_eye_views(Scene{}, bad), std::invalid_argument);
}

// The rows come out top first (OSMesa's buffer is bottom-up): an object above the line of sight
// is in the upper half of the image.
TEST(EyeViews, ImageRowsAreTopFirst) {
  const OculomotorModel m = default_model();
  Scene s;
  s.fixation_target = FixationTarget{m.p_HEye(Side::Right) + Vec3(0, 1, 0.2), 0.01, {1, 0, 1}};
  const auto b = find_color(render_eye_views(s, poses_for(m, {}, {}))[0], kMagenta);
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->y, 120 - focal_px(RenderOptions{}) * 0.2, kPixelTolerance);
}

// Where the core profile is unavailable the renderer falls back to a legacy context
// (EYESIM_GL_CONTEXT=legacy forces it on a new thread): same shaders, the same pixels.
TEST(EyeViews, LegacyContextFallbackRendersTheSameImage) {
  const OculomotorModel m = default_model();
  const Scene room = load_scene("room");
  const auto poses = poses_for(m, {deg_to_rad(5), deg_to_rad(-3), 0}, {});
  const auto core = render_eye_views(room, poses);
  ASSERT_EQ(::setenv("EYESIM_GL_CONTEXT", "legacy", 1), 0);
  std::array<Image, 2> legacy;
  DriverInfo info;
  std::thread t([&] {
    info = render_driver_info();
    legacy = render_eye_views(room, poses);
  });
  t.join();
  ::unsetenv("EYESIM_GL_CONTEXT");
  EXPECT_FALSE(info.core_profile);
  EXPECT_FALSE(info.gl_version.empty());
  EXPECT_EQ(info.gl_version.find("Core"), std::string::npos) << info.gl_version;
  EXPECT_EQ(legacy[0].rgb, core[0].rgb);
  EXPECT_EQ(legacy[1].rgb, core[1].rgb);
}

// A plane textured from a PNG file shows the image upright and unmirrored: a 2×2 texture (red,
// green / blue, yellow) on a plane facing the eye fills its four quadrants in that order.
TEST(EyeViews, TexturedPlaneShowsThePngUpright) {
  const std::string dir = ::testing::TempDir();
  Image tex;
  tex.width = 2;
  tex.height = 2;
  tex.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 0};
  write_png_file(dir + "eyesim_texture_2x2.png", tex);
  const std::string scene_path = dir + "eyesim_textured_scene.json";
  std::ofstream(scene_path) << R"({"schema": "eyesim.scene/1", "name": "tex", "background": [0, 0, 0], "objects": [
    {"type": "plane", "center": [0.031, 1, 0], "normal": [0, -1, 0], "up": [0, 0, 1], "size": [0.5, 0.4],
     "color": [1, 1, 1], "unlit": true, "texture": {"file": "eyesim_texture_2x2.png"}}]})";
  const Scene s = load_scene(scene_path);
  ASSERT_TRUE(s.objects.at(0).texture);
  const OculomotorModel m = default_model();
  auto poses = poses_for(m, {}, {});
  poses[0].p_HEye = Vec3(0.031, 0, 0);
  const Image img = render_eye_views(s, poses)[0];
  const double f = focal_px(RenderOptions{});
  const auto at = [&](double dx_m, double dz_m) {  // pixel of the plane point (0.031 + dx, 1, dz)
    const int i = static_cast<int>(160 + f * dx_m), j = static_cast<int>(120 - f * dz_m);
    const auto* p = &img.rgb[3 * (j * img.width + i)];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  constexpr int kTol = 3;  // 8-bit rounding of linear filtering at a texel centre
  const auto near = [&](std::array<int, 3> got, std::array<int, 3> want) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(got[k] - want[k]) > kTol) return false;
    return true;
  };
  EXPECT_TRUE(near(at(-0.125, 0.1), {255, 0, 0}));    // top left: the PNG's first pixel
  EXPECT_TRUE(near(at(0.125, 0.1), {0, 255, 0}));     // top right
  EXPECT_TRUE(near(at(-0.125, -0.1), {0, 0, 255}));   // bottom left
  EXPECT_TRUE(near(at(0.125, -0.1), {255, 255, 0}));  // bottom right
}

// The optional depth image gives the distance along the line of sight: a wall 1 m ahead of an
// eye looking straight at it is at 1 m in every pixel it covers (a plane perpendicular to the
// axis), whatever the pixel's eccentricity; the background is +infinity; an eye adducted 20° (towards
// the nose) sees the point of the wall on its line of sight at 1/cos 20°.
TEST(EyeViews, DepthImageIsTheDistanceAlongTheLineOfSight) {
  constexpr double kDepthTolerance = 1e-4;  // m; 24-bit buffer, resolution 6e-6 m at 1 m
  const OculomotorModel m = default_model();
  Scene s;
  SceneObject wall;
  wall.type = ShapeType::Plane;
  wall.plane = Plane{m.p_HEye(Side::Right) + Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), {1.0, 0.4}};
  s.objects.push_back(wall);
  RenderOptions o;
  o.depth = true;
  auto poses = poses_for(m, {}, {});
  const Image straight = render_eye_views(s, poses, o)[0];
  ASSERT_EQ(straight.depth.size(), 320u * 240u);
  EXPECT_NEAR(straight.depth[120 * 320 + 160], 1.0, kDepthTolerance);
  EXPECT_NEAR(straight.depth[80 * 320 + 100], 1.0, kDepthTolerance);
  EXPECT_TRUE(std::isinf(straight.depth[0]));  // corner: beyond the 1 m × 0.4 m wall
  poses[0] = compute_eye_camera_pose(m, Side::Right, compute_R_OE(Side::Right, {deg_to_rad(20), 0, 0}));
  const Image turned = render_eye_views(s, poses, o)[0];
  // The line of sight meets the wall at distance 1/cos 20° from the eye. The axis passes between
  // pixel columns 159 and 160, and the slanted wall's depth changes by ≈ 7e-4 m per half pixel
  // there: average the two columns.
  const double on_axis = 0.5 * (turned.depth[120 * 320 + 159] + turned.depth[120 * 320 + 160]);
  EXPECT_NEAR(on_axis, 1.0 / std::cos(deg_to_rad(20)), kDepthTolerance);
  EXPECT_TRUE(render_eye_views(s, poses)[0].depth.empty());
}

// Each frame in flight has its own context: two threads rendering at once get the same pixels as
// one thread alone (llvmpipe is deterministic), and neither disturbs the other's framebuffer size.
TEST(EyeViews, TwoThreadsRenderTheSameImagesAtOnce) {
  const OculomotorModel m = default_model();
  const Scene room = load_scene("room");
  const auto poses = poses_for(m, {deg_to_rad(-8), deg_to_rad(4), deg_to_rad(2)}, {deg_to_rad(8), deg_to_rad(4), 0});
  RenderOptions small;
  RenderOptions big;
  big.width = 200;
  big.height = 100;
  const auto ref_small = render_eye_views(room, poses, small);
  const auto ref_big = render_eye_views(room, poses, big);
  bool same_small = true, same_big = true;
  std::thread a([&] {
    for (int i = 0; i < 20; ++i) same_small = same_small && render_eye_views(room, poses, small)[1].rgb == ref_small[1].rgb;
  });
  std::thread b([&] {
    for (int i = 0; i < 20; ++i) same_big = same_big && render_eye_views(room, poses, big)[0].rgb == ref_big[0].rgb;
  });
  a.join();
  b.join();
  EXPECT_TRUE(same_small);
  EXPECT_TRUE(same_big);
}

// A server's worker threads take turns: a thread that renders after another has finished uses the
// context that one left (no new context, ~20 ms each, per thread), and the images are unchanged;
// only frames drawn at the same time need a context each.
TEST(EyeViews, ThreadsTakingTurnsShareOneContext) {
  const OculomotorModel m = default_model();
  const Scene room = load_scene("room");
  const auto poses = poses_for(m, {deg_to_rad(6), deg_to_rad(-4), 0}, {});
  const auto ref = render_eye_views(room, poses);
  const int contexts = render_context_count();
  EXPECT_GE(contexts, 1);
  for (int i = 0; i < 6; ++i) {
    std::array<Image, 2> img;
    std::thread t([&] { img = render_eye_views(room, poses); });
    t.join();
    EXPECT_EQ(img[0].rgb, ref[0].rgb) << "thread " << i;
    EXPECT_EQ(img[1].rgb, ref[1].rgb) << "thread " << i;
  }
  EXPECT_EQ(render_context_count(), contexts);
  std::vector<std::thread> at_once;
  for (int i = 0; i < 3; ++i)
    at_once.emplace_back([&] {
      for (int k = 0; k < 5; ++k) (void)render_eye_views(room, poses);
    });
  for (auto& t : at_once) t.join();
  EXPECT_LE(render_context_count(), contexts + 3);
}

long resident_kib() {
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// A server renders thousands of frames: one context per thread, reused, so 1,000 binocular
// renders do not grow the resident memory beyond a few MB.
TEST(EyeViews, ThousandRendersKeepResidentMemoryStable) {
  constexpr long kAllowedGrowthKiB = 4 * 1024;  // "a few MB"; one leaked 320×240 RGBA buffer per frame would be 300 MB
  const OculomotorModel m = default_model();
  const Scene room = load_scene("room");
  const auto poses = poses_for(m, {}, {});
  for (int i = 0; i < 50; ++i) (void)render_eye_views(room, poses);
  const long before = resident_kib();
  for (int i = 0; i < 1000; ++i) {
    const auto img = render_eye_views(room, poses);
    ASSERT_EQ(img[0].rgb.size(), 320u * 240u * 3u);
  }
  const long after = resident_kib();
  EXPECT_LT(after - before, kAllowedGrowthKiB) << "resident " << before << " KiB -> " << after << " KiB";
}

// The driver is named: OSMesa's llvmpipe (or softpipe), GL ≥ 3.3, and GL calls reach OSMesa.
TEST(EyeViews, DriverInfoNamesTheGlVersionAndRenderer) {
  const DriverInfo d = render_driver_info();
  EXPECT_FALSE(d.gl_version.empty());
  EXPECT_FALSE(d.gl_renderer.empty());
  EXPECT_FALSE(d.glsl_version.empty());
  EXPECT_NE(d.gl_renderer.find("pipe"), std::string::npos) << d.gl_renderer;
  if (d.core_profile) EXPECT_NE(d.gl_version.find("Core"), std::string::npos) << d.gl_version;
  std::printf("GL_VERSION %s | GL_RENDERER %s | core profile %d\n", d.gl_version.c_str(), d.gl_renderer.c_str(), d.core_profile);
}

}  // namespace
}  // namespace eyesim::render
