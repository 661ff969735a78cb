// Hess chart drawing (reports/src/hess_chart.cpp): one drawing, three formats; the red points are
// drawn where the numbers say (pixels sampled on the PNG, not a golden image).
#include "eyesim/reports/hess_chart.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "eyesim/engine/units.hpp"
#include "png_pixels.hpp"

namespace eyesim::reports {
namespace {

using testing::PngImage;
using testing::Rgb;

std::vector<clinical::HessChart> vi_charts() {
  return clinical::compute_hess(clinical::build_patient_eyes(clinical::load_patient("r-vi-palsy"), ""),
                                clinical::default_hess_targets());
}

TEST(HessChart, RedPointsAreWhereTheNumbersSay) {
  const auto charts = vi_charts();
  HessChartStyle style;
  const std::string png = render_hess_charts(charts, style, ImageFormat::Png);
  const PngImage img(png);
  ASSERT_EQ(img.status(), CAIRO_STATUS_SUCCESS);
  for (const auto& chart : charts) {
    const int panel = chart.plotted == Side::Left ? 0 : 1;
    for (size_t i : {size_t{4}, size_t{5}}) {  // primary position and 15° right gaze
      const auto& p = chart.points[i];
      const Point2 red = hess_chart_position(charts, style, panel, units::rad_to_deg(p.following_eye.gaze.az),
                                             units::rad_to_deg(p.following_eye.gaze.el));
      const Rgb c = img.at(red.x, red.y);
      EXPECT_GT(c.r, 180) << "panel " << panel << " point " << i;
      EXPECT_LT(c.g, 90);
      EXPECT_LT(c.b, 90);
    }
    // A blue target the red point has left (the esotropia moved it by > 3°).
    const auto& primary = chart.points[4];
    ASSERT_GT(std::abs(units::rad_to_deg(primary.hd)), 3);
    const Point2 blue = hess_chart_position(charts, style, panel, 0, 0);
    const Rgb c = img.at(blue.x, blue.y);
    EXPECT_GT(c.b, 180);
    EXPECT_LT(c.r, 90);
  }
}

TEST(HessChart, SvgAndPdfAreWellFormed) {
  const auto charts = vi_charts();
  const std::string svg = render_hess_charts(charts, {}, ImageFormat::Svg);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const std::string pdf = render_hess_charts(charts, {}, ImageFormat::Pdf);
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
}

// Overlay (post-op, orange) and measured points (green) are drawn where their numbers say.
TEST(HessChart, OverlayAndMeasuredPoints) {
  const clinical::Patient p = clinical::parse_patient_json(R"({"schema":"eyesim.patient/1","id":"m",
    "eyes":{"right":{"disorders":[{"type":"nerve_palsy","nerve":"VI","severity":0.5}]}},
    "scenarios":{"post":{"right":{"surgeries":[{"type":"recession","muscle":"MR","mm":3}]}}},
    "measured":{"charts":[{"fixing":"left","points":[{"target":{"az":15,"el":15},"following_eye":{"az":7,"el":22}}]}]}})");
  const auto targets = clinical::default_hess_targets();
  const auto pre = clinical::compute_hess(clinical::build_patient_eyes(p, ""), targets);
  HessChartStyle style;
  style.overlay = clinical::compute_hess(clinical::build_patient_eyes(p, "post"), targets);
  style.overlay_label = "post";
  style.measured = measured_points(p);
  ASSERT_EQ(style.measured.size(), 1u);
  EXPECT_EQ(style.measured[0].plotted, Side::Right);
  const std::string png = render_hess_charts(pre, style, ImageFormat::Png);
  const PngImage img(png);
  ASSERT_EQ(img.status(), CAIRO_STATUS_SUCCESS);
  const Point2 g = hess_chart_position(pre, style, 1, 7, 22);
  const Rgb green = img.at(g.x, g.y);
  EXPECT_GT(green.g, 120);
  EXPECT_LT(green.r, 80);
  // The overlay's primary-position point of the right-eye panel: a hollow orange ring (sample its rim).
  const auto& post_primary = style.overlay[1].points[4];
  const Point2 o = hess_chart_position(pre, style, 1, units::rad_to_deg(post_primary.following_eye.gaze.az),
                                       units::rad_to_deg(post_primary.following_eye.gaze.el));
  bool orange = false;
  for (double dx = -4.5; dx <= 4.5; dx += 0.5) {
    const Rgb c = img.at(o.x + dx, o.y);
    orange |= c.r > 200 && c.g > 100 && c.g < 190 && c.b < 80;
  }
  EXPECT_TRUE(orange);
}

// Points far outside ±35° (a large deviation) widen the axes instead of being clipped.
TEST(HessChart, LargeDeviationsAreNotClipped) {
  auto charts = vi_charts();
  charts[0].points[4].following_eye.gaze.az = units::deg_to_rad(44);
  HessChartStyle style;
  // If the left panel's axes reach 44°, its point at +44° lies left of the right panel's −44°
  // (the panels are separated by a margin); with ±35° axes it would spill into the right panel.
  const Point2 far = hess_chart_position(charts, style, 0, 44, 0);
  EXPECT_LT(far.x, hess_chart_position(charts, style, 1, -44, 0).x);
}

}  // namespace
}  // namespace eyesim::reports
