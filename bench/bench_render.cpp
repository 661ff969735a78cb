// Renderer speed (docs/benchmarks.md §Issue 13): a binocular pair of the room scene at 320×240
// and 640×480 (goals 5 ms and 15 ms on one core), and the PNG encoding of one 640×480 frame
// (goal 5 ms). The driver string is printed first, since the numbers belong to it.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "eyesim/engine/model_io.hpp"
#include "eyesim/render/eye_views.hpp"
#include "eyesim/render/png.hpp"

namespace {

using namespace eyesim;
using namespace eyesim::render;

std::array<EyeCameraPose, 2> fixating_poses(const OculomotorModel& m) {
  const double h = m.interpupillary_distance / 2;
  return {compute_eye_camera_pose(m, Side::Right, compute_R_OE(Side::Right, fick_from_gaze(Side::Right, {std::atan2(-h, 0.5), 0}, 0))),
          compute_eye_camera_pose(m, Side::Left, compute_R_OE(Side::Left, fick_from_gaze(Side::Left, {std::atan2(h, 0.5), 0}, 0)))};
}

void BM_RenderPairRoom(benchmark::State& state) {
  const OculomotorModel m = load_builtin_model(default_model_name());
  const Scene room = load_scene("room");
  const auto poses = fixating_poses(m);
  RenderOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(render_eye_views(room, poses, o));
  state.SetLabel(render_driver_info().gl_renderer);
}
BENCHMARK(BM_RenderPairRoom)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_EncodePng640x480(benchmark::State& state) {
  const OculomotorModel m = load_builtin_model(default_model_name());
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  const Image frame = render_eye_views(load_scene("room"), fixating_poses(m), o)[0];
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string png = encode_png(frame);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng640x480)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  const DriverInfo d = render_driver_info();
  std::printf("GL_VERSION: %s\nGL_RENDERER: %s\ncore profile: %s\n", d.gl_version.c_str(), d.gl_renderer.c_str(),
              d.core_profile ? "yes" : "no");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
