// Plots of trajectories, the main sequence and the metabolic map (reports/src/plots.cpp): every
// format is a valid file, the drawing says what the data say, and bad data are refused.
#include "eyesim/reports/plots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eyesim/engine/units.hpp"
#include "png_pixels.hpp"

namespace eyesim::reports {
namespace {

using testing::PngImage;
using testing::Rgb;

std::vector<TrajectorySample> ramp_trajectory() {
  std::vector<TrajectorySample> traj;
  for (int i = 0; i <= 100; ++i) {
    TrajectorySample s;
    s.time = i * 1e-3;
    for (EyeSample* e : {&s.right, &s.left}) {
      e->pose = {units::deg_to_rad(0.1 * i), 0, 0};
      e->w_OE_O = Vec3(units::deg_to_rad(100.0), 0, 0);
      for (Muscle m : kAllMuscles) e->activation[m] = 0.1;
    }
    traj.push_back(s);
  }
  return traj;
}

std::vector<MetabolicMapCell> map_grid(int n, bool converged) {
  std::vector<MetabolicMapCell> g;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double lr = static_cast<double>(i) / (n - 1), mr = static_cast<double>(j) / (n - 1);
      g.push_back({lr, mr, 40 * (mr - lr), 0.01 + 0.04 * lr, converged});
    }
  return g;
}

TEST(Plots, EveryFormatIsAValidFile) {
  const PlotStyle style;
  const auto traj = ramp_trajectory();
  const std::vector<MainSequencePoint> ms{{5, 236, 34}, {15, 265, 96}};
  const auto grid = map_grid(11, true);
  for (ImageFormat f : {ImageFormat::Svg, ImageFormat::Png, ImageFormat::Pdf}) {
    for (const std::string& bytes : {render_trajectory_plot(traj, true, true, style, f),
                                     render_main_sequence_plot(ms, style, f),
                                     render_metabolic_map_plot(grid, 11, {{0.5, 0.5, "effort 0°"}}, style, f)}) {
      if (f == ImageFormat::Svg) EXPECT_NE(bytes.find("<svg"), std::string::npos);
      if (f == ImageFormat::Pdf) EXPECT_EQ(bytes.rfind("%PDF-", 0), 0u);
      if (f == ImageFormat::Png) {
        const PngImage img(bytes);
        ASSERT_EQ(img.status(), CAIRO_STATUS_SUCCESS);
        EXPECT_EQ(img.width(), static_cast<int>(style.width_pt * style.png_scale));
        EXPECT_EQ(img.height(), static_cast<int>(style.height_pt * style.png_scale));
      }
    }
  }
}

TEST(Plots, LeftEyeIsDashedOnlyWhenBothEyesAreShown) {
  // The trajectory figure draws the right eye solid and the left eye dashed (paper's Figs. 8-10).
  const auto traj = ramp_trajectory();
  const std::string both = render_trajectory_plot(traj, true, true, {}, ImageFormat::Svg);
  const std::string right = render_trajectory_plot(traj, true, false, {}, ImageFormat::Svg);
  EXPECT_NE(both.find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(right.find("stroke-dasharray"), std::string::npos);
}

TEST(Plots, MetabolicMapColoursFollowEnergyAndGreyMarksFailures) {
  PlotStyle style;
  const int n = 21;
  const PngImage img(render_metabolic_map_plot(map_grid(n, true), n, {}, style, ImageFormat::Png));
  ASSERT_EQ(img.status(), CAIRO_STATUS_SUCCESS);
  auto at = [&](const PngImage& im, double lr, double mr) {
    const Point2 p = metabolic_map_position(style, lr, mr);
    return im.at(p.x * style.png_scale, p.y * style.png_scale);
  };
  // Energy rises with LR in this grid: low energy is dark blue, high energy yellow.
  const Rgb low = at(img, 0.125, 0.375), high = at(img, 0.925, 0.375);
  EXPECT_LT(low.r, 90);
  EXPECT_GT(low.b, low.r);
  EXPECT_GT(high.r, 200);
  EXPECT_GT(high.g, 180);
  EXPECT_LT(high.b, 80);
  // Cells whose equilibrium failed are grey, never a colour from a made-up energy.
  const PngImage failed(render_metabolic_map_plot(map_grid(n, false), n, {}, style, ImageFormat::Png));
  const Rgb g = at(failed, 0.425, 0.375);
  EXPECT_NEAR(g.r, 204, 3);
  EXPECT_NEAR(g.g, 204, 3);
  EXPECT_NEAR(g.b, 204, 3);
}

TEST(Plots, NonFiniteOrMalformedDataAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto traj = ramp_trajectory();
  traj[50].left.pose.v = nan;
  EXPECT_THROW(render_trajectory_plot(traj, true, true, {}, ImageFormat::Svg), std::invalid_argument);
  // The NaN is in the left eye, which a right-eye-only plot does not draw.
  EXPECT_NO_THROW(render_trajectory_plot(traj, true, false, {}, ImageFormat::Svg));
  EXPECT_THROW(render_trajectory_plot({}, true, true, {}, ImageFormat::Svg), std::invalid_argument);
  EXPECT_THROW(render_main_sequence_plot({{5, nan, 30}}, {}, ImageFormat::Svg), std::invalid_argument);
  auto grid = map_grid(5, true);
  EXPECT_THROW(render_metabolic_map_plot(grid, 6, {}, {}, ImageFormat::Svg), std::invalid_argument);
  grid[3].energy_j = nan;
  EXPECT_THROW(render_metabolic_map_plot(grid, 5, {}, {}, ImageFormat::Svg), std::invalid_argument);
  grid[3].converged = false;  // a failed cell's numbers are not used
  EXPECT_NO_THROW(render_metabolic_map_plot(grid, 5, {}, {}, ImageFormat::Svg));
}

}  // namespace
}  // namespace eyesim::reports
