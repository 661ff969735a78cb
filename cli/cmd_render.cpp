// eyesim render: what both eyes see of a scene at one gaze direction, as one PNG.
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/render/eye_views.hpp"
#include "eyesim/render/png.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim render --gaze AZ,EL -o FILE.png [--scene NAME|FILE] [--size WxH]
                     [--fov DEG] [--model NAME|FILE]

Renders the views of both eyes, cameras at the globe centres (the model's IPD), both
lines of sight parallel along the gaze direction (looking at infinity), each eye's
torsion from Listing's law, image up = the globe's own up. Writes one PNG with the
left eye's image on the left and the right eye's on the right (parallel viewing).

  --gaze AZ,EL   gaze direction in degrees in the head frame (az +patient's right, el +up),
                 each within ±60
  -o FILE        the PNG to write (written atomically; nothing is written on failure)
  --scene S      built-in scene (room, hess-screen, checkerboard-wall; default room) or a
                 scene .json file (schema eyesim.scene/1, docs/render.md)
  --size WxH     size of each eye's image in pixels (default 320x240, each 16..4096)
  --fov DEG      horizontal field of view of each eye in degrees (default 60, 1..170)
  --model M      built-in model name, a model .json file or an OpenSim .osim model

Exit codes: 0 written, 1 rendering or writing failed, 2 bad input (the message names the
argument, or the scene file's JSON path).
)";

std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  char tail = 0;
  if (x == std::string::npos || std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 ||
      w > 4096 || h > 4096)
    throw InputError("--size", "must be WxH with each in 16..4096 pixels, e.g. 640x480; got \"" + text + "\"");
  return {w, h};
}

}  // namespace

int run_render(const Argv& argv) {
  const Args args(argv, {"--gaze", "-o", "--scene", "--size", "--fov", "--model"}, {});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positionals().empty()) throw InputError(args.positionals()[0], "unexpected argument");
  const std::array<double, 2> gaze_deg = parse_gaze_option_deg(args);
  const GazeDirection gaze{units::deg_to_rad(gaze_deg[0]), units::deg_to_rad(gaze_deg[1])};
  const auto out = args.value("-o");
  if (!out || out->empty()) throw InputError("-o", "is required (the PNG file to write)");
  render::RenderOptions options;
  std::tie(options.width, options.height) = parse_size(args.value_or("--size", "320x240"));
  if (const auto fov = args.value("--fov")) {
    const double deg = parse_number_list(*fov, 1, "--fov")[0];
    options.horizontal_fov = units::deg_to_rad(require_in_range(deg, 1, 170, "--fov"));
  }
  render::Scene scene;
  try {
    scene = render::load_scene(args.value_or("--scene", "room"));
  } catch (const InputError& e) {
    throw InputError("--scene " + e.where(), e.reason());
  }
  const OculomotorModel model = load_model_option(args);

  std::array<render::EyeCameraPose, 2> poses;
  for (const Side side : {Side::Right, Side::Left}) {
    const FickAngles q = fick_from_gaze(side, gaze, 0);
    poses[side == Side::Right ? 0 : 1] =
        render::compute_eye_camera_pose(model, side, compute_R_OE(side, compute_listing_pose(q.h, q.v)));
  }
  const auto views = render::render_eye_views(scene, poses, options);
  // Left eye on the left, right eye on the right.
  render::Image pair;
  pair.width = 2 * options.width;
  pair.height = options.height;
  pair.rgb.resize(static_cast<size_t>(pair.width) * pair.height * 3);
  const size_t row = static_cast<size_t>(options.width) * 3;
  for (int y = 0; y < options.height; ++y) {
    std::copy_n(views[1].rgb.begin() + y * row, row, pair.rgb.begin() + 2 * y * row);
    std::copy_n(views[0].rgb.begin() + y * row, row, pair.rgb.begin() + (2 * y + 1) * row);
  }
  render::write_png_file(*out, pair);
  const render::DriverInfo d = render::render_driver_info();
  std::printf("wrote %s: scene %s, gaze az %+.1f el %+.1f deg, left | right eye, %dx%d each (%s, %s)\n", out->c_str(),
              scene.name.c_str(), gaze_deg[0], gaze_deg[1], options.width, options.height, d.gl_renderer.c_str(),
              d.gl_version.c_str());
  return 0;
}

}  // namespace eyesim::cli
