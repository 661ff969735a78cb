#pragma once
// Drawing primitives shared by the report pages (private to reports/).
#include <cairo.h>

#include <string>
#include <vector>

#include "eyesim/reports/hess_chart.hpp"

namespace eyesim::reports {
/// Text at (x, y) baseline, DejaVu Sans; align 0 = left, 0.5 = centred, 1 = right.
void draw_text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false, double align = 0);
/// The two Hess charts in the box [0, style.width_pt] × [0, style.height_pt] of the current
/// user space (translate/scale first to place them on a page).
void draw_hess_charts(cairo_t* cr, const std::vector<clinical::HessChart>& charts, const HessChartStyle& style);
}  // namespace eyesim::reports
