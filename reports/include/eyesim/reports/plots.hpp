#pragma once
/// Figures for the other outputs (issue #6): saccade/trajectory plots in the layout of the seed's
/// Figs. 8–10 (pose, angular speed and activations against time), the main sequence with the human
/// band, and the metabolic map of the seed's Fig. 4 with iso-position lines. The same drawing goes to
/// SVG, PNG or PDF (hess_chart.hpp's ImageFormat).
#include <string>
#include <vector>

#include "eyesim/engine/dynamics.hpp"
#include "eyesim/reports/hess_chart.hpp"

namespace eyesim::reports {

struct PlotStyle {
  double width_pt = 900, height_pt = 640;
  double png_scale = 1.5;
  std::string title;
};

/// Each render_* function returns the file's bytes. Failure: std::invalid_argument if the data hold
/// a NaN/inf or are malformed (empty trajectory, grid not n × n), so that no NaN reaches a figure;
/// std::runtime_error if cairo fails.

/// Pose (h, v, t), angular speed and the six activations against time; right eye solid, left dashed.
std::string render_trajectory_plot(const std::vector<TrajectorySample>& traj, bool right, bool left,
                                   const PlotStyle& style, ImageFormat format);

/// One panel of a comparison plot: a quantity computed by eyesim beside a reference series at the
/// same times (e.g. OpenSim's result).
struct ComparisonPanel {
  std::string y_label;
  std::vector<double> ours, reference;
};
/// Stacked panels against time [s → drawn in ms]: ours solid (colour), the reference dashed (black).
/// Every panel's series must have time.size() values.
std::string render_comparison_plot(const std::vector<double>& time_s, const std::vector<ComparisonPanel>& panels,
                                   const std::string& ours_label, const std::string& reference_label,
                                   const PlotStyle& style, ImageFormat format);

struct MainSequencePoint {
  double amplitude_deg, peak_velocity_dps, duration_ms;
};
/// Peak velocity and duration against amplitude, with the human normative band (213 ± 29,
/// 352 ± 50, 455 ± 67 °/s at 5/15/30°; duration 2.2·A + 21 ms ± 20 %).
std::string render_main_sequence_plot(const std::vector<MainSequencePoint>& points, const PlotStyle& style,
                                      ImageFormat format);

struct MetabolicMapCell {
  double lr, mr, h_deg, energy_j;
  bool converged;
};
struct MetabolicMapMark {
  double lr, mr;
  std::string label;
};
/// Energy of holding 1 s over the LR × MR grid (colour), iso-position lines of h every 10°, and marks.
/// `grid[i * n + j]` is LR = i/(n-1), MR = j/(n-1); cells that did not converge are drawn grey.
std::string render_metabolic_map_plot(const std::vector<MetabolicMapCell>& grid, int n,
                                      const std::vector<MetabolicMapMark>& marks, const PlotStyle& style,
                                      ImageFormat format);

/// Where activation (lr, mr) lands on the metabolic map, in points from the top left (PNG pixels
/// are points × png_scale).
Point2 metabolic_map_position(const PlotStyle& style, double lr, double mr);

}  // namespace eyesim::reports
