#include "eyesim/reports/hess_report.hpp"

#include "eyesim/clinical/clinical_words.hpp"

#include <cairo-pdf.h>
#include <cairo.h>

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "drawing.hpp"
#include "eyesim/clinical/hess_reading.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/engine/version.hpp"

namespace eyesim::reports {
namespace {

using units::rad_to_deg;

std::string pct(double x) { return std::to_string(static_cast<int>(std::lround(100 * x))) + " %"; }
std::string mm(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", x);
  return b;
}

std::string fmt(double x, int decimals) { return signed_fixed(x, decimals); }

std::string today() {
  const std::time_t t = std::time(nullptr);
  char b[16];
  std::strftime(b, sizeof b, "%Y-%m-%d", std::gmtime(&t));
  return b;
}

// A 3×3 squint-angle table (rows el +15/0/−15, columns az −15/0/+15, patient's view).
void squint_table(cairo_t* cr, double x, double y, const clinical::HessChart& c, bool pd, const std::string& title) {
  draw_text(cr, x, y, title, 9, true);
  const double cw = 82, rh = 30;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      const double az = -15 + 15 * k, el = 15 - 15 * r;
      const double cx = x + k * cw, cy = y + 8 + r * rh;
      cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
      cairo_set_line_width(cr, 0.5);
      cairo_rectangle(cr, cx, cy, cw, rh);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      for (const auto& p : c.points) {
        if (p.field != "inner" || std::abs(rad_to_deg(p.target.az) - az) > 1e-6 || std::abs(rad_to_deg(p.target.el) - el) > 1e-6)
          continue;
        if (!p.converged) {
          draw_text(cr, cx + 4, cy + 12, "not converged", 7);
          continue;
        }
        const double hd = pd ? units::rad_to_pd(p.hd) : rad_to_deg(p.hd), vd = pd ? units::rad_to_pd(p.vd) : rad_to_deg(p.vd);
        draw_text(cr, cx + 4, cy + 12, "HD " + fmt(hd, 1) + "  VD " + fmt(vd, 1), 7.5);
        draw_text(cr, cx + 4, cy + 24, "T " + fmt(rad_to_deg(p.torsion), 1) + (p.reachable ? "" : "  *"), 7.5);
      }
    }
  }
}

std::vector<std::string> parameter_changes(const clinical::PatientEye& e) {
  std::vector<std::string> out;
  for (Muscle m : kAllMuscles) {
    const MuscleParameters &p = e.model.muscles[m], &r = e.reference.muscles[m];
    const std::string name = std::string(muscle_name(m)) + ": ";
    auto add = [&](const std::string& what) { out.push_back(name + what); };
    if (e.innervation.gain[m] != 1) add("innervation gain " + pct(e.innervation.gain[m]));
    if (e.innervation.phasic_gain[m] != 1) add("phasic (version) gain " + pct(e.innervation.phasic_gain[m]));
    if (p.activation_cap != r.activation_cap) add("maximum activation " + pct(p.activation_cap));
    if (p.passive_force_scale != r.passive_force_scale) add("passive stiffness x" + fmt(p.passive_force_scale, 2).substr(1));
    if (p.active_force_scale != r.active_force_scale) add("contractile force x" + fmt(p.active_force_scale, 2).substr(1));
    if (p.max_isometric_force != r.max_isometric_force)
      add("maximum force " + fmt(units::N_to_gf(p.max_isometric_force), 1).substr(1) + " g");
    if ((p.p_EIns - r.p_EIns).norm() > 1e-7) add("insertion moved " + mm(1e3 * (p.p_EIns - r.p_EIns).norm()));
    if ((p.p_OPul - r.p_OPul).norm() > 1e-7) add("pulley moved " + mm(1e3 * (p.p_OPul - r.p_OPul).norm()));
    if (std::abs(p.tendon_slack_length - r.tendon_slack_length) > 1e-7)
      add("tendon " + fmt(1e3 * (p.tendon_slack_length - r.tendon_slack_length), 1) + " mm");
    if (std::abs(p.optimal_fiber_length - r.optimal_fiber_length) > 1e-7)
      add("fibre length " + fmt(1e3 * (p.optimal_fiber_length - r.optimal_fiber_length), 1) + " mm");
    for (Muscle j : kAllMuscles) {
      const double w = e.innervation.routing(static_cast<int>(m), static_cast<int>(j));
      if (m != j && w != 0) add("co-innervated by the " + std::string(muscle_name(j)) + " command (" + pct(w) + ")");
      if (m == j && w != 1) add("own command routed at " + pct(w));
    }
  }
  return out;
}

void wrap(cairo_t* cr, double x, double& y, const std::string& text, double size, double width) {
  // Greedy word wrap with the toy text API.
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  std::string line, word;
  auto flush = [&] {
    if (line.empty()) return;
    draw_text(cr, x, y, line, size);
    y += size * 1.35;
    line.clear();
  };
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ' ') {
      const std::string trial = line.empty() ? word : line + " " + word;
      cairo_text_extents_t e;
      cairo_text_extents(cr, trial.c_str(), &e);
      if (e.x_advance > width && !line.empty()) {
        flush();
        line = word;
      } else {
        line = trial;
      }
      word.clear();
    } else {
      word += text[i];
    }
  }
  flush();
}

}  // namespace

std::vector<std::string> describe_eye(const clinical::EyeSpec& eye, const std::vector<clinical::Surgery>& planned) {
  std::vector<std::string> out;
  for (const auto& d : eye.disorders) out.push_back(clinical::describe_disorder(d));
  for (const auto& s : eye.surgeries) out.push_back("surgery: " + clinical::describe_surgery(s));
  for (const auto& s : planned) out.push_back("planned: " + clinical::describe_surgery(s));
  return out;
}

std::string render_hess_report(const clinical::Patient& patient, const ReportOptions& o, ReportChartPlacement* placement) {
  const double W = o.letter ? 612 : 595.28, H = o.letter ? 792 : 841.89, M = 40;
  const clinical::PatientEyes eyes = clinical::build_patient_eyes(patient, o.scenario);
  const auto charts = clinical::compute_hess(eyes, clinical::default_hess_targets());
  const clinical::HessReading reading = clinical::read_hess(charts, o.pd_units);
  std::string out;
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(append_to_string, &out, W, H);
  const std::string title = "Hess-Lancaster report: " + (patient.name.empty() ? patient.id : patient.name);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, title.c_str());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_AUTHOR, "eyesim");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, (std::string("eyesim ") + version_string()).c_str());
  const std::string date = o.date.empty() ? today() : o.date;
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, (date + "T00:00:00").c_str());
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 0, 0, 0);

  // Page 1: identity, description, reading, charts, tables, info box.
  double y = M + 8;
  draw_text(cr, M, y, "Hess-Lancaster report", 16, true);
  y += 20;
  draw_text(cr, M, y, "Patient: " + (patient.name.empty() ? patient.id : patient.name) + "   (id " + patient.id + ")", 10);
  y += 14;
  draw_text(cr, M, y, "Date: " + date + "    Model: " + eyes.base.name + "    Scenario: " + eyes.scenario, 10);
  y += 18;
  for (Side side : {Side::Right, Side::Left}) {
    const auto words = describe_eye(patient.eye(side), clinical::scenario_surgeries(patient, o.scenario, side));
    std::string line = std::string(side == Side::Right ? "Right eye: " : "Left eye: ");
    if (words.empty()) line += "no disorder or surgery";
    for (size_t i = 0; i < words.size(); ++i) line += (i ? "; " : "") + words[i];
    wrap(cr, M, y, line, 9.5, W - 2 * M);
  }
  y += 4;
  draw_text(cr, M, y, "Reading", 10, true);
  y += 13;
  wrap(cr, M, y, reading.sentence, 9.5, W - 2 * M);
  y += 4;
  // The charts are laid out at their standalone size and scaled onto the page (vector output).
  HessChartStyle cs;
  cs.width_pt = 720;  // drawn at 720 pt and scaled by ~0.72: chart labels stay legible in print
  cs.height_pt = 390;
  cs.pd_units = o.pd_units;
  cs.label = eyes.scenario;
  cs.measured = measured_points(patient);
  const double k = (W - 2 * M) / cs.width_pt;
  if (placement) *placement = {M, y, k, cs};
  cairo_save(cr);
  cairo_translate(cr, M, y);
  cairo_scale(cr, k, k);
  draw_hess_charts(cr, charts, cs);
  cairo_restore(cr);
  y += k * cs.height_pt + 14;
  const std::string unit = o.pd_units ? "PD" : "deg";
  for (const auto& c : charts) {
    const bool left_panel = c.plotted == Side::Left;
    squint_table(cr, left_panel ? M : W / 2 + 8, y,  c, o.pd_units,
                 std::string(left_panel ? "Left eye plotted, right eye fixing" : "Right eye plotted, left eye fixing") +
                     " (" + unit + ")");
  }
  y += 8 + 3 * 30 + 20;
  cairo_set_source_rgb(cr, 0.96, 0.96, 0.96);
  cairo_rectangle(cr, M, y - 11, W - 2 * M, 62);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  double iy = y + 2;
  wrap(cr, M + 6, iy,
       "Units: HD/VD in " + std::string(o.pd_units ? "prism dioptres (100 tan, per component)" : "degrees") +
           "; torsion in degrees, objective (Fick), + incyclo. Signs: HD + eso; VD + right eye higher. Model: " +
           eyes.base.name + "; innervation law: tonic (a0 = 0.1), Listing torsion; Hering's law (SEE++/Orbit "
           "procedure); fixation at infinity. * = the fixing eye could not reach the target. Tables in the "
           "patient's view (patient's right on the right). eyesim " + version_string() + ".",
       8, W - 2 * M - 12);
  cairo_show_page(cr);

  // Comparison page.
  if (o.compare_with) {
    const clinical::PatientEyes post_eyes = clinical::build_patient_eyes(patient, *o.compare_with);
    const auto post = clinical::compute_hess(post_eyes, clinical::default_hess_targets());
    double yy = M + 8;
    draw_text(cr, M, yy, "Comparison: " + eyes.scenario + " vs " + post_eyes.scenario, 14, true);
    yy += 18;
    wrap(cr, M, yy, "After (" + post_eyes.scenario + "): " + clinical::read_hess(post, o.pd_units).sentence, 9.5, W - 2 * M);
    for (const auto* set : {&charts, &post}) {
      draw_text(cr, M, yy + 4, set == &charts ? eyes.scenario : post_eyes.scenario, 10, true);
      cairo_save(cr);
      cairo_translate(cr, M, yy + 6);
      cairo_scale(cr, k, k);
      draw_hess_charts(cr, *set, cs);
      cairo_restore(cr);
      yy += k * cs.height_pt + 14;
    }
    draw_text(cr, M, yy, "Change per gaze (after - before), left eye fixing, " + unit + ":", 9, true);
    yy += 13;
    for (size_t i = 0; i < charts[1].points.size() && i < post[1].points.size(); ++i) {
      const auto &a = charts[1].points[i], &b = post[1].points[i];
      if (a.field != "inner" || !a.converged || !b.converged) continue;
      auto u = [&](double r) { return o.pd_units ? units::rad_to_pd(r) : rad_to_deg(r); };
      draw_text(cr, M + static_cast<double>(i % 3) * 170, yy, "(" + fmt(rad_to_deg(a.target.az), 0) + ", " + fmt(rad_to_deg(a.target.el), 0) +
                                               "): HD " + fmt(u(b.hd) - u(a.hd), 1) + " VD " + fmt(u(b.vd) - u(a.vd), 1), 8);
      if (i % 3 == 2) yy += 12;
    }
    cairo_show_page(cr);
  }

  // Last page: parameters that differ from the healthy reference.
  y = M + 8;
  draw_text(cr, M, y, "Muscle parameters that differ from the healthy reference", 14, true);
  y += 20;
  for (Side side : {Side::Right, Side::Left}) {
    draw_text(cr, M, y, side == Side::Right ? "Right eye" : "Left eye", 11, true);
    y += 15;
    const auto changes = parameter_changes(eyes.eye(side));
    if (changes.empty()) {
      draw_text(cr, M + 10, y, "none", 9.5);
      y += 13;
    }
    for (const auto& c : changes) {
      draw_text(cr, M + 10, y, c, 9.5);
      y += 13;
    }
    y += 8;
  }
  cairo_show_page(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t sstatus = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS || sstatus != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo failed to write the report");
  return out;
}

}  // namespace eyesim::reports
