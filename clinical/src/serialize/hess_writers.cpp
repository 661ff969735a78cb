// The Hess result as JSON (DESIGN.md §5, docs/cli.md) and as the text table.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "eyesim/clinical/serialize.hpp"
#include "hess_json.hpp"
#include "pretty_json.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/engine/detail/json_finite.hpp"

namespace eyesim::clinical {
namespace {

using nlohmann::json;
using units::rad_to_deg;

json deviation_json(double hd, double vd, double torsion) {
  return {{"hd", rad_to_deg(hd)},           {"vd", rad_to_deg(vd)},          {"torsion", rad_to_deg(torsion)},
          {"hd_pd", units::rad_to_pd(hd)}, {"vd_pd", units::rad_to_pd(vd)}};
}
json eye_json(const EyePosition& e) {
  return {{"az", rad_to_deg(e.gaze.az)}, {"el", rad_to_deg(e.gaze.el)}, {"torsion", rad_to_deg(e.torsion)}};
}

json point_json(const HessPoint& p) {
  json jp = {{"field", p.field},
             {"target", {{"az", rad_to_deg(p.target.az)}, {"el", rad_to_deg(p.target.el)}}},
             {"reachable", p.reachable},
             {"converged", p.converged}};
  if (!p.converged) {
    jp["message"] = p.message;
    return jp;
  }
  jp["intended"] = {{"az", rad_to_deg(p.intended.az)}, {"el", rad_to_deg(p.intended.el)}};
  jp["fixing_eye"] = eye_json(p.fixing_eye);
  jp["following_eye"] = eye_json(p.following_eye);
  jp["deviation"] = deviation_json(p.hd, p.vd, p.torsion);
  if (!p.reachable) jp["fixation_error_deg"] = rad_to_deg(p.fixation_error);
  return jp;
}

// Null where a position was not charted or did not converge.
json squint_table_json(const SquintTable& t) {
  json table = json::array();
  for (size_t r = 0; r < 3; ++r) {
    json row = json::array();
    for (size_t k = 0; k < 3; ++k) {
      const auto& c = t[r][k];
      json cell = nullptr;
      if (c && c->converged) {
        cell = deviation_json(c->hd, c->vd, c->torsion);
        cell["az"] = kSquintTableAzimuthsDeg[k];
        cell["el"] = kSquintTableElevationsDeg[r];
        cell["reachable"] = c->reachable;
      }
      row.push_back(cell);
    }
    table.push_back(row);
  }
  return table;
}

std::string printf_string(const char* format, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

void append_table_text(std::string& out, const HessChart& ch, const SquintTable& table, bool pd) {
  auto in_units = [pd](double rad) { return pd ? units::rad_to_pd(rad) : rad_to_deg(rad); };
  out += printf_string("\n%s eye plotted, %s eye fixing — squint-angle table, patient's view (patient's right on the right):\n",
                       ch.plotted == Side::Right ? "Right" : "Left", ch.fixing == Side::Right ? "right" : "left");
  for (size_t r = 0; r < 3; ++r) {
    std::string line;
    for (size_t k = 0; k < 3; ++k) {
      const auto& c = table[r][k];
      std::string cell = "          (no point)          ";
      if (c && !c->converged) cell = printf_string("%-30s", "  not converged");
      else if (c)
        cell = printf_string("HD %+6.1f VD %+6.1f T %+5.1f%s", unsigned_zero(in_units(c->hd), 1),
                             unsigned_zero(in_units(c->vd), 1), unsigned_zero(rad_to_deg(c->torsion), 1),
                             c->reachable ? " " : "*");
      line += "  " + cell;
    }
    out += printf_string("  el %+3.0f%s\n", kSquintTableElevationsDeg[r], line.c_str());
  }
  out += "  (columns az -15, 0, +15; * = the fixing eye could not reach the target)\n";
  out += "  all points: field  target(az,el)   following eye(az,el,torsion)   HD      VD      T\n";
  for (const auto& p : ch.points) {
    if (!p.converged) {
      out += printf_string("    %-6s (%+5.1f,%+5.1f)  not converged: %s\n", p.field.c_str(), rad_to_deg(p.target.az),
                           rad_to_deg(p.target.el), p.message.c_str());
      continue;
    }
    const std::string short_by =
        p.reachable ? "" : "  (fixing eye short by " + printf_string("%.2f", rad_to_deg(p.fixation_error)) + " deg)";
    out += printf_string("    %-6s (%+5.1f,%+5.1f)  (%+6.2f,%+6.2f,%+6.2f)        %+6.2f  %+6.2f  %+5.2f%s\n",
                         p.field.c_str(), unsigned_zero(rad_to_deg(p.target.az), 1),
                         unsigned_zero(rad_to_deg(p.target.el), 1), unsigned_zero(rad_to_deg(p.following_eye.gaze.az), 2),
                         unsigned_zero(rad_to_deg(p.following_eye.gaze.el), 2),
                         unsigned_zero(rad_to_deg(p.following_eye.torsion), 2), unsigned_zero(in_units(p.hd), 2),
                         unsigned_zero(in_units(p.vd), 2), unsigned_zero(rad_to_deg(p.torsion), 2), short_by.c_str());
  }
}

json chart_json(const HessChart& ch) {
  json points = json::array();
  for (const HessPoint& p : ch.points) points.push_back(point_json(p));
  return {{"fixing", std::string(side_name(ch.fixing))}, {"plotted", std::string(side_name(ch.plotted))}, {"points", points}};
}

}  // namespace

nlohmann::json hess_json(const HessResult& r) {
  json charts = json::array();
  for (size_t i = 0; i < r.charts.size(); ++i) {
    json ch = chart_json(r.charts[i]);
    ch["squint_table"] = squint_table_json(r.squint_tables[i]);
    charts.push_back(ch);
  }
  json doc = {{"patient", r.patient_id},
              {"patient_name", r.patient_name},
              {"model", r.model_name},
              {"scenario", r.scenario},
              {"innervation_law", r.innervation_law},
              {"head_tilt_deg", units::rad_to_deg(r.head_tilt)},
              {"units", r.pd_units ? "pd" : "deg"},
              {"charts", charts}};
  if (r.reading)
    doc["reading"] = {{"sentence", r.reading->sentence},
                      {"significant", r.reading->significant},
                      {"paretic", r.reading->paretic ? json(std::string(side_name(*r.reading->paretic))) : json(nullptr)},
                      {"muscle", r.reading->muscle},
                      {"direction", r.reading->direction}};
  if (!r.overlay.empty()) {
    json overlay = json::array();
    for (const HessChart& ch : r.overlay) overlay.push_back(chart_json(ch));
    doc["overlay_scenario"] = r.overlay_scenario;
    doc["overlay"] = overlay;
  }
  doc["warnings"] = r.warnings;
  json failures = json::array();
  for (const HessFailure& f : r.failures)
    failures.push_back({{"fixing", std::string(side_name(f.fixing))},
                        {"target", {{"az", rad_to_deg(f.target.az)}, {"el", rad_to_deg(f.target.el)}}},
                        {"message", f.message}});
  doc["failures"] = failures;
  eyesim::detail::require_finite_json(doc);
  return doc;
}

namespace {

// The same document as hess_json, streamed (pretty_json.hpp): each object's keys in std::map order.
void write_angles(detail::PrettyJson& w, const GazeDirection& g) {
  w.begin_object();
  w.key("az");
  w.number(rad_to_deg(g.az));
  w.key("el");
  w.number(rad_to_deg(g.el));
  w.end_object();
}

void write_eye(detail::PrettyJson& w, const EyePosition& e) {
  w.begin_object();
  w.key("az");
  w.number(rad_to_deg(e.gaze.az));
  w.key("el");
  w.number(rad_to_deg(e.gaze.el));
  w.key("torsion");
  w.number(rad_to_deg(e.torsion));
  w.end_object();
}

// The members of deviation_json (hd, hd_pd, torsion, vd, vd_pd), with `between` called where a
// squint cell's "reachable" sorts (after hd_pd) — the object itself is opened by the caller.
template <typename Between>
void write_deviation_members(detail::PrettyJson& w, double hd, double vd, double torsion, const Between& between) {
  w.key("hd");
  w.number(rad_to_deg(hd));
  w.key("hd_pd");
  w.number(units::rad_to_pd(hd));
  between();
  w.key("torsion");
  w.number(rad_to_deg(torsion));
  w.key("vd");
  w.number(rad_to_deg(vd));
  w.key("vd_pd");
  w.number(units::rad_to_pd(vd));
}

void write_point(detail::PrettyJson& w, const HessPoint& p) {
  w.begin_object();
  w.key("converged");
  w.boolean(p.converged);
  if (p.converged) {
    w.key("deviation");
    w.begin_object();
    write_deviation_members(w, p.hd, p.vd, p.torsion, [] {});
    w.end_object();
  }
  w.key("field");
  w.string(p.field);
  if (p.converged) {
    if (!p.reachable) {
      w.key("fixation_error_deg");
      w.number(rad_to_deg(p.fixation_error));
    }
    w.key("fixing_eye");
    write_eye(w, p.fixing_eye);
    w.key("following_eye");
    write_eye(w, p.following_eye);
    w.key("intended");
    write_angles(w, p.intended);
  } else {
    w.key("message");
    w.string(p.message);
  }
  w.key("reachable");
  w.boolean(p.reachable);
  w.key("target");
  write_angles(w, p.target);
  w.end_object();
}

void write_squint_table(detail::PrettyJson& w, const SquintTable& t) {
  w.begin_array();
  for (size_t r = 0; r < 3; ++r) {
    w.begin_array();
    for (size_t k = 0; k < 3; ++k) {
      const auto& c = t[r][k];
      if (!(c && c->converged)) {
        w.null();
        continue;
      }
      w.begin_object();
      w.key("az");
      w.number(kSquintTableAzimuthsDeg[k]);
      w.key("el");
      w.number(kSquintTableElevationsDeg[r]);
      write_deviation_members(w, c->hd, c->vd, c->torsion, [&] {
        w.key("reachable");
        w.boolean(c->reachable);
      });
      w.end_object();
    }
    w.end_array();
  }
  w.end_array();
}

void write_chart(detail::PrettyJson& w, const HessChart& ch, const SquintTable* table) {
  w.begin_object();
  w.key("fixing");
  w.string(side_name(ch.fixing));
  w.key("plotted");
  w.string(side_name(ch.plotted));
  w.key("points");
  w.begin_array();
  for (const HessPoint& p : ch.points) write_point(w, p);
  w.end_array();
  if (table) {
    w.key("squint_table");
    write_squint_table(w, *table);
  }
  w.end_object();
}

}  // namespace

std::string write_hess_json(const HessResult& r) {
  std::string out;
  out.reserve(16384);
  detail::PrettyJson w(out);
  w.begin_object();
  w.key("charts");
  w.begin_array();
  for (size_t i = 0; i < r.charts.size(); ++i) write_chart(w, r.charts[i], &r.squint_tables[i]);
  w.end_array();
  w.key("failures");
  w.begin_array();
  for (const HessFailure& f : r.failures) {
    w.begin_object();
    w.key("fixing");
    w.string(side_name(f.fixing));
    w.key("message");
    w.string(f.message);
    w.key("target");
    write_angles(w, f.target);
    w.end_object();
  }
  w.end_array();
  w.key("head_tilt_deg");
  w.number(units::rad_to_deg(r.head_tilt));
  w.key("innervation_law");
  w.string(r.innervation_law);
  w.key("model");
  w.string(r.model_name);
  if (!r.overlay.empty()) {
    w.key("overlay");
    w.begin_array();
    for (const HessChart& ch : r.overlay) write_chart(w, ch, nullptr);
    w.end_array();
    w.key("overlay_scenario");
    w.string(r.overlay_scenario);
  }
  w.key("patient");
  w.string(r.patient_id);
  w.key("patient_name");
  w.string(r.patient_name);
  if (r.reading) {
    w.key("reading");
    w.begin_object();
    w.key("direction");
    w.string(r.reading->direction);
    w.key("muscle");
    w.string(r.reading->muscle);
    w.key("paretic");
    if (r.reading->paretic) w.string(side_name(*r.reading->paretic));
    else w.null();
    w.key("sentence");
    w.string(r.reading->sentence);
    w.key("significant");
    w.boolean(r.reading->significant);
    w.end_object();
  }
  w.key("scenario");
  w.string(r.scenario);
  w.key("units");
  w.string(r.pd_units ? "pd" : "deg");
  w.key("warnings");
  w.begin_array();
  for (const std::string& s : r.warnings) w.string(s);
  w.end_array();
  w.end_object();
  // A NaN or infinity: hess_json throws the NonFiniteError naming its path, as before.
  if (!w.finite()) return hess_json(r).dump(2) + "\n";
  out += '\n';
  return out;
}

void require_finite_result(const HessResult& r) {
  for (const auto* set : {&r.charts, &r.overlay})
    for (const HessChart& ch : *set)
      for (const HessPoint& p : ch.points)
        if (p.converged)
          for (double x : {p.hd, p.vd, p.torsion, p.fixation_error, p.intended.az, p.intended.el, p.fixing_eye.gaze.az,
                           p.fixing_eye.gaze.el, p.fixing_eye.torsion, p.following_eye.gaze.az, p.following_eye.gaze.el,
                           p.following_eye.torsion})
            require_finite(x, "Hess point");
}

std::string write_hess_text(const HessResult& r) {
  require_finite_result(r);
  std::string out = printf_string("Hess-Lancaster: patient %s (%s), scenario %s, model %s\n", r.patient_id.c_str(),
                                  r.patient_name.c_str(), r.scenario.c_str(), r.model_name.c_str());
  out += printf_string(
      "deviations in %s; HD + eso, VD + = plotted eye lower (R fixing) / higher (L fixing), torsion + incyclo\n",
      r.pd_units ? "prism dioptres" : "degrees");
  if (r.head_tilt != 0)
    out += printf_string("head tilted %.0f deg to the patient's %s shoulder (Bielschowsky); both eyes counter-roll\n",
                         std::abs(units::rad_to_deg(r.head_tilt)), r.head_tilt > 0 ? "right" : "left");
  for (size_t i = 0; i < r.charts.size(); ++i) append_table_text(out, r.charts[i], r.squint_tables[i], r.pd_units);
  return out;
}

}  // namespace eyesim::clinical
