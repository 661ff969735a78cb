#include "eyesim/reports/plots.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "drawing.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::reports {
namespace {

using units::rad_to_deg;

// Every plot: white page, optional title, then the figure (drawing.hpp's one path per format).
std::string render(const PlotStyle& s, ImageFormat f, const std::function<void(cairo_t*)>& draw) {
  return render_figure(f, s.width_pt, s.height_pt, s.png_scale, s.title.empty() ? "eyesim plot" : s.title,
                       [&](cairo_t* cr) {
                         cairo_set_source_rgb(cr, 1, 1, 1);
                         cairo_paint(cr);
                         if (!s.title.empty()) {
                           cairo_set_source_rgb(cr, 0, 0, 0);
                           draw_text(cr, s.width_pt / 2, 22, s.title, 14, true, 0.5);
                         }
                         draw(cr);
                       });
}

struct Axes {
  double x, y, w, h, x0, x1, y0, y1;
  double px(double v) const { return x + (v - x0) / (x1 - x0) * w; }
  double py(double v) const { return y + h - (v - y0) / (y1 - y0) * h; }
};

double nice_step(double span) {
  const double raw = span / 5, p = std::pow(10, std::floor(std::log10(raw))), m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

void frame(cairo_t* cr, const Axes& a, const std::string& xlabel, const std::string& ylabel) {
  cairo_set_line_width(cr, 0.4);
  const double sx = nice_step(a.x1 - a.x0), sy = nice_step(a.y1 - a.y0);
  char b[32];
  for (double v = std::ceil(a.x0 / sx) * sx; v <= a.x1 + 1e-9; v += sx) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, a.px(v), a.y), cairo_line_to(cr, a.px(v), a.y + a.h), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    draw_text(cr, a.px(v), a.y + a.h + 11, b, 8, false, 0.5);
  }
  for (double v = std::ceil(a.y0 / sy) * sy; v <= a.y1 + 1e-9; v += sy) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, a.x, a.py(v)), cairo_line_to(cr, a.x + a.w, a.py(v)), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
    draw_text(cr, a.x - 4, a.py(v) + 3, b, 8, false, 1.0);
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, a.x, a.y, a.w, a.h);
  cairo_stroke(cr);
  draw_text(cr, a.x + a.w / 2, a.y + a.h + 24, xlabel, 9, false, 0.5);
  cairo_save(cr);
  cairo_translate(cr, a.x - 34, a.y + a.h / 2);
  cairo_rotate(cr, -units::kPi / 2);
  draw_text(cr, 0, 0, ylabel, 9, false, 0.5);
  cairo_restore(cr);
}

void polyline(cairo_t* cr, const Axes& a, const std::vector<double>& x, const std::vector<double>& y, double r, double g,
              double b, bool dashed) {
  if (x.empty()) return;
  cairo_save(cr);
  cairo_rectangle(cr, a.x, a.y, a.w, a.h);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, r, g, b);
  cairo_set_line_width(cr, 1.3);
  const double dash[] = {5, 3};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
  cairo_new_path(cr);
  for (size_t i = 0; i < x.size(); ++i) i ? cairo_line_to(cr, a.px(x[i]), a.py(y[i])) : cairo_move_to(cr, a.px(x[i]), a.py(y[i]));
  cairo_stroke(cr);
  cairo_restore(cr);
}

void legend_entry(cairo_t* cr, double& x, double y, double r, double g, double b, bool dashed, const std::string& label) {
  cairo_set_source_rgb(cr, r, g, b);
  cairo_set_line_width(cr, 1.5);
  const double dash[] = {4, 2};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
  cairo_move_to(cr, x, y - 3), cairo_line_to(cr, x + 16, y - 3), cairo_stroke(cr);
  cairo_set_dash(cr, dash, 0, 0);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  draw_text(cr, x + 20, y, label, 8);
  x += 30 + 5.5 * static_cast<double>(label.size());
}

std::pair<double, double> range_of(const std::vector<std::vector<double>>& series, double pad) {
  double lo = 1e300, hi = -1e300;
  for (const auto& s : series)
    for (double v : s) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) lo -= 1, hi += 1;
  const double m = pad * (hi - lo);
  return {lo - m, hi + m};
}

void require_finite(double x, const std::string& what) {
  if (!std::isfinite(x)) throw std::invalid_argument("plot: non-finite " + what);
}

Axes metabolic_map_axes(const PlotStyle& s) {
  const double top = s.title.empty() ? 24 : 44, lm = 70;
  const double size = std::min(s.width_pt - lm - 140, s.height_pt - top - 60);
  return {lm, top, size, size, 0, 1, 0, 1};
}

const double kMuscleColour[kNumMuscles][3] = {{0.85, 0.1, 0.1}, {0.1, 0.3, 0.9}, {0.1, 0.6, 0.2},
                                              {0.6, 0.3, 0.0}, {0.5, 0.1, 0.6}, {0.0, 0.6, 0.6}};

}  // namespace

std::string render_trajectory_plot(const std::vector<TrajectorySample>& traj, bool right, bool left, const PlotStyle& s,
                                   ImageFormat format) {
  if (traj.empty()) throw std::invalid_argument("plot: empty trajectory");
  for (const auto& x : traj) {
    const std::string at = " at t = " + std::to_string(x.time) + " s";
    require_finite(x.time, "time" + at);
    for (const EyeSample* e : {&x.right, &x.left})
      if ((e == &x.right && right) || (e == &x.left && left)) {
        for (double v : {e->pose.h, e->pose.v, e->pose.t, e->w_OE_O.norm()}) require_finite(v, "pose or speed" + at);
        for (Muscle m : kAllMuscles) require_finite(e->activation[m], "activation" + at);
      }
  }
  return render(s, format, [&](cairo_t* cr) {
    std::vector<double> t;
    for (const auto& x : traj) t.push_back(units::s_to_ms(x.time));
    const double top = s.title.empty() ? 20 : 40, gap = 46, lm = 70, w = s.width_pt - lm - 30;
    const double ph = (s.height_pt - top - 3 * gap) / 3;
    const double tmin = t.empty() ? 0 : t.front(), tmax = t.empty() ? 1 : std::max(t.back(), t.front() + 1);
    std::vector<std::pair<Side, bool>> eyes;
    if (right) eyes.push_back({Side::Right, false});
    if (left) eyes.push_back({Side::Left, true});
    auto series = [&](Side side, const std::function<double(const EyeSample&)>& f) {
      std::vector<double> v;
      for (const auto& x : traj) v.push_back(f(side == Side::Right ? x.right : x.left));
      return v;
    };
    // Panel 1: Fick angles.
    std::vector<std::vector<double>> all;
    for (auto [side, d] : eyes)
      for (auto f : {+[](const EyeSample& e) { return rad_to_deg(e.pose.h); }, +[](const EyeSample& e) { return rad_to_deg(e.pose.v); },
                     +[](const EyeSample& e) { return rad_to_deg(e.pose.t); }})
        all.push_back(series(side, f));
    auto [y0, y1] = range_of(all, 0.08);
    Axes a{lm, top, w, ph, tmin, tmax, y0, y1};
    frame(cr, a, "time (ms)", "Fick angle (deg)");
    size_t k = 0;
    for (auto [side, dashed] : eyes)
      for (int c = 0; c < 3; ++c, ++k) polyline(cr, a, t, all[k], kMuscleColour[c][0], kMuscleColour[c][1], kMuscleColour[c][2], dashed);
    double lx = lm + 4;
    legend_entry(cr, lx, top - 4, kMuscleColour[0][0], kMuscleColour[0][1], kMuscleColour[0][2], false, "h (+add)");
    legend_entry(cr, lx, top - 4, kMuscleColour[1][0], kMuscleColour[1][1], kMuscleColour[1][2], false, "v (+elev)");
    legend_entry(cr, lx, top - 4, kMuscleColour[2][0], kMuscleColour[2][1], kMuscleColour[2][2], false, "t (+intors)");
    if (right && left) legend_entry(cr, lx, top - 4, 0.3, 0.3, 0.3, true, "left eye dashed");
    // Panel 2: angular speed.
    std::vector<std::vector<double>> sp;
    for (auto [side, d] : eyes) sp.push_back(series(side, [](const EyeSample& e) { return rad_to_deg(e.w_OE_O.norm()); }));
    auto [s0, s1] = range_of(sp, 0.08);
    Axes b{lm, top + ph + gap, w, ph, tmin, tmax, std::min(0.0, s0), s1};
    frame(cr, b, "time (ms)", "angular speed (deg/s)");
    for (size_t i = 0; i < eyes.size(); ++i) polyline(cr, b, t, sp[i], 0.15, 0.15, 0.15, eyes[i].second);
    // Panel 3: activations, 0..1 (the fixation range: 1 = the seed's F_max), taller when a burst
    // uses the muscles' tetanic reserve above it; then a grey line marks 1.
    double a_top = 1;
    for (auto [side, dashed] : eyes)
      for (Muscle m : kAllMuscles)
        for (double v : series(side, [m](const EyeSample& e) { return e.activation[m]; })) a_top = std::max(a_top, v);
    Axes c{lm, top + 2 * (ph + gap), w, ph, tmin, tmax, 0, a_top > 1 ? a_top * 1.05 : 1};
    frame(cr, c, "time (ms)", "activation");
    if (a_top > 1) {
      cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
      cairo_set_line_width(cr, 0.8);
      const double dash[] = {2, 2};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_move_to(cr, c.x, c.py(1)), cairo_line_to(cr, c.x + c.w, c.py(1)), cairo_stroke(cr);
      cairo_set_dash(cr, dash, 0, 0);
      draw_text(cr, c.x + c.w - 4, c.py(1) - 3, "fixation maximum (F_max); above: burst reserve", 7, false, 1.0);
    }
    for (auto [side, dashed] : eyes)
      for (Muscle m : kAllMuscles) {
        const int i = static_cast<int>(m);
        polyline(cr, c, t, series(side, [m](const EyeSample& e) { return e.activation[m]; }), kMuscleColour[i][0],
                 kMuscleColour[i][1], kMuscleColour[i][2], dashed);
      }
    lx = lm + 4;
    for (Muscle m : kAllMuscles) {
      const int i = static_cast<int>(m);
      legend_entry(cr, lx, top + 2 * (ph + gap) - 4, kMuscleColour[i][0], kMuscleColour[i][1], kMuscleColour[i][2], false,
                   std::string(muscle_name(m)));
    }
  });
}

std::string render_comparison_plot(const std::vector<double>& time_s, const std::vector<ComparisonPanel>& panels,
                                   const std::string& ours_label, const std::string& reference_label, const PlotStyle& s,
                                   ImageFormat format) {
  if (time_s.empty() || panels.empty()) throw std::invalid_argument("plot: no data to compare");
  for (double t : time_s) require_finite(t, "time");
  for (const ComparisonPanel& p : panels) {
    if (p.ours.size() != time_s.size() || p.reference.size() != time_s.size())
      throw std::invalid_argument("plot: panel \"" + p.y_label + "\" does not have one value per time");
    for (double v : p.ours) require_finite(v, p.y_label);
    for (double v : p.reference) require_finite(v, p.y_label);
  }
  return render(s, format, [&](cairo_t* cr) {
    std::vector<double> t;
    for (double x : time_s) t.push_back(units::s_to_ms(x));
    const double top = s.title.empty() ? 20 : 40, gap = 46, lm = 70, w = s.width_pt - lm - 30;
    const double n = static_cast<double>(panels.size());
    const double ph = (s.height_pt - top - n * gap) / n;
    const double tmin = t.front(), tmax = std::max(t.back(), t.front() + 1);
    for (size_t i = 0; i < panels.size(); ++i) {
      const ComparisonPanel& p = panels[i];
      auto [y0, y1] = range_of({p.ours, p.reference}, 0.08);
      Axes a{lm, top + static_cast<double>(i) * (ph + gap), w, ph, tmin, tmax, y0, y1};
      frame(cr, a, "time (ms)", p.y_label);
      const double* c = kMuscleColour[i % kNumMuscles];
      polyline(cr, a, t, p.reference, 0, 0, 0, true);
      polyline(cr, a, t, p.ours, c[0], c[1], c[2], false);
      double lx = lm + 4;
      legend_entry(cr, lx, a.y - 4, c[0], c[1], c[2], false, ours_label);
      legend_entry(cr, lx, a.y - 4, 0, 0, 0, true, reference_label);
    }
  });
}

std::string render_main_sequence_plot(const std::vector<MainSequencePoint>& pts, const PlotStyle& s, ImageFormat format) {
  for (const auto& p : pts)
    for (double v : {p.amplitude_deg, p.peak_velocity_dps, p.duration_ms}) require_finite(v, "main-sequence point");
  return render(s, format, [&](cairo_t* cr) {
    const double top = s.title.empty() ? 24 : 44, lm = 70, w = (s.width_pt - 2 * lm - 20) / 2, h = s.height_pt - top - 60;
    double amax = 35;
    for (const auto& p : pts) amax = std::max(amax, p.amplitude_deg + 5);
    // Human band: mean ± SD at 5/15/30°, linearly interpolated (and held beyond).
    const double A[3] = {5, 15, 30}, V[3] = {213, 352, 455}, SD[3] = {29, 50, 67};
    auto band = [&](double a, double sign) {
      if (a <= A[0]) return V[0] + sign * SD[0];
      for (int i = 0; i < 2; ++i)
        if (a <= A[i + 1]) {
          const double f = (a - A[i]) / (A[i + 1] - A[i]);
          return V[i] + f * (V[i + 1] - V[i]) + sign * (SD[i] + f * (SD[i + 1] - SD[i]));
        }
      return V[2] + sign * SD[2];
    };
    double vmax = 600;
    for (const auto& p : pts) vmax = std::max(vmax, 1.1 * p.peak_velocity_dps);
    Axes a{lm, top, w, h, 0, amax, 0, vmax};
    frame(cr, a, "amplitude (deg)", "peak velocity (deg/s)");
    cairo_set_source_rgba(cr, 0.2, 0.5, 0.9, 0.18);
    cairo_new_path(cr);
    for (double x = 2; x <= amax; x += 0.5) cairo_line_to(cr, a.px(x), a.py(band(x, 1)));
    for (double x = amax; x >= 2; x -= 0.5) cairo_line_to(cr, a.px(x), a.py(band(x, -1)));
    cairo_close_path(cr);
    cairo_fill(cr);
    double dmax = 2.2 * amax + 40;
    for (const auto& p : pts) dmax = std::max(dmax, 1.1 * p.duration_ms);
    Axes b{2 * lm + w, top, w, h, 0, amax, 0, dmax};
    frame(cr, b, "amplitude (deg)", "duration (ms)");
    cairo_set_source_rgba(cr, 0.2, 0.5, 0.9, 0.18);
    cairo_new_path(cr);
    for (double x = 0; x <= amax; x += 0.5) cairo_line_to(cr, b.px(x), b.py(1.2 * (2.2 * x + 21)));
    for (double x = amax; x >= 0; x -= 0.5) cairo_line_to(cr, b.px(x), b.py(0.8 * (2.2 * x + 21)));
    cairo_close_path(cr);
    cairo_fill(cr);
    for (const auto& p : pts) {
      cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
      cairo_new_path(cr);
      cairo_arc(cr, a.px(p.amplitude_deg), a.py(p.peak_velocity_dps), 4, 0, 2 * units::kPi);
      cairo_fill(cr);
      cairo_new_path(cr);
      cairo_arc(cr, b.px(p.amplitude_deg), b.py(p.duration_ms), 4, 0, 2 * units::kPi);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    draw_text(cr, lm, top - 6, "blue band: human normative values (mean +- SD; duration 2.2A + 21 ms +- 20 %); red: eyesim", 8);
  });
}

std::string render_metabolic_map_plot(const std::vector<MetabolicMapCell>& grid, int n,
                                      const std::vector<MetabolicMapMark>& marks, const PlotStyle& s, ImageFormat format) {
  if (n < 2 || grid.size() != static_cast<size_t>(n) * static_cast<size_t>(n))
    throw std::invalid_argument("plot: metabolic map grid must hold n x n cells, n >= 2");
  for (const auto& c : grid)
    if (c.converged)
      for (double v : {c.lr, c.mr, c.h_deg, c.energy_j}) require_finite(v, "metabolic map cell");
  for (const auto& m : marks) require_finite(m.lr + m.mr, "metabolic map mark " + m.label);
  return render(s, format, [&](cairo_t* cr) {
    const Axes a = metabolic_map_axes(s);
    const double top = a.y, lm = a.x, size = a.w;
    double emin = 1e300, emax = -1e300;
    for (const auto& c : grid)
      if (c.converged) emin = std::min(emin, c.energy_j), emax = std::max(emax, c.energy_j);
    if (!(emax > emin)) emax = emin + 1;
    auto colour = [&](double e, double& r, double& g, double& b) {  // dark blue -> yellow
      const double f = std::clamp((e - emin) / (emax - emin), 0.0, 1.0);
      r = 0.1 + 0.9 * f, g = 0.1 + 0.8 * f, b = 0.5 - 0.4 * f;
    };
    // Each grid value fills the square around its point, clipped to the axes; no antialiasing so
    // that neighbouring squares meet without hairline seams.
    const double cell = size / (n - 1);
    cairo_save(cr);
    cairo_rectangle(cr, a.x, a.y, a.w, a.h);
    cairo_clip(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (const auto& c : grid) {
      double r = 0.8, g = 0.8, b = 0.8;
      if (c.converged) colour(c.energy_j, r, g, b);
      cairo_set_source_rgb(cr, r, g, b);
      cairo_rectangle(cr, a.px(c.lr) - cell / 2, a.py(c.mr) - cell / 2, cell + 0.5, cell + 0.5);
      cairo_fill(cr);
    }
    cairo_restore(cr);
    // Iso-position lines (h every 10°): marching squares on the grid (grid[i*n + j]: LR i, MR j).
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 1.0);
    for (double level = -40; level <= 40; level += 10) {
      for (int i = 0; i + 1 < n; ++i)
        for (int j = 0; j + 1 < n; ++j) {
          const MetabolicMapCell* q[4] = {&grid[i * n + j], &grid[(i + 1) * n + j], &grid[(i + 1) * n + j + 1], &grid[i * n + j + 1]};
          bool ok = true;
          for (auto* c : q) ok = ok && c->converged;
          if (!ok) continue;
          std::vector<std::pair<double, double>> cross;
          for (int e = 0; e < 4; ++e) {
            const auto *p0 = q[e], *p1 = q[(e + 1) % 4];
            if ((p0->h_deg - level) * (p1->h_deg - level) < 0) {
              const double f = (level - p0->h_deg) / (p1->h_deg - p0->h_deg);
              cross.push_back({p0->lr + f * (p1->lr - p0->lr), p0->mr + f * (p1->mr - p0->mr)});
            }
          }
          if (cross.size() >= 2) {
            cairo_move_to(cr, a.px(cross[0].first), a.py(cross[0].second));
            cairo_line_to(cr, a.px(cross[1].first), a.py(cross[1].second));
            cairo_stroke(cr);
          }
        }
    }
    frame(cr, a, "lateral rectus activation", "medial rectus activation");
    for (size_t k = 0; k < marks.size(); ++k) {
      const MetabolicMapMark& m = marks[k];
      cairo_set_source_rgb(cr, 0.9, 0.1, 0.8);
      cairo_new_path(cr);
      cairo_arc(cr, a.px(m.lr), a.py(m.mr), 4.5, 0, 2 * units::kPi);
      cairo_fill(cr);
      // Marks often coincide (effort and metabolic optima at primary): alternate the label rows.
      draw_text(cr, a.px(m.lr) + 7, a.py(m.mr) + (k % 2 ? 10 : -5), m.label, 8);
    }
    // Colour bar.
    const double bx = lm + size + 30;
    for (int k = 0; k < 100; ++k) {
      double r, g, b;
      colour(emin + (emax - emin) * k / 99.0, r, g, b);
      cairo_set_source_rgb(cr, r, g, b);
      cairo_rectangle(cr, bx, top + size * (1 - (k + 1) / 100.0), 16, size / 100 + 0.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f J", emax);
    draw_text(cr, bx + 20, top + 8, buf, 8);
    std::snprintf(buf, sizeof buf, "%.4f J", emin);
    draw_text(cr, bx + 20, top + size, buf, 8);
    draw_text(cr, bx, top - 6, "energy for 1 s", 8);
    draw_text(cr, lm, top - 6, "white lines: iso-position, h every 10 deg (Fick, + adduction); magenta: minimum-effort and minimum-metabolic innervations", 8);
  });
}

Point2 metabolic_map_position(const PlotStyle& s, double lr, double mr) {
  const Axes a = metabolic_map_axes(s);
  return {a.px(lr), a.py(mr)};
}

}  // namespace eyesim::reports
