// eyesim hess: binocular Hess–Lancaster charts of a patient under Hering's law.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "eyesim/clinical/hess.hpp"
#include "eyesim/engine/atomic_file.hpp"
#include "eyesim/reports/hess_chart.hpp"
#include "eyesim/engine/units.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

constexpr const char* kHelp = R"(Usage: eyesim hess PATIENT [--scenario NAME] [--fixing right|left|both]
                   [--targets FILE] [--units deg|pd] [--json]

Hess–Lancaster charts under Hering's law (the SEE++/Orbit procedure): for each target of the
fixing eye, the command the healthy reference eye would need, sent to both of the patient's
eyes; the plotted point is where the other eye settles.

  PATIENT          a patient file (.json) or an example patient id (eyesim hess --list)
  --scenario NAME  add the surgeries of a named plan (default: pre-op)
  --fixing F       right, left or both (default both: two charts)
  --targets FILE   JSON array of {"az": deg, "el": deg[, "field": name]} instead of the
                   default inner (9 at 15 deg) and outer (8 at 30 deg) fields
  --units U        deviations in deg (default) or pd (prism dioptres, 100·tan per component)
  --json           the JSON of docs/cli.md
  --format F -o FILE  draw the charts instead: svg, png or pdf (written atomically); measured
                   points of the patient file are drawn in green
  --overlay NAME   with --format: draw scenario NAME over the charts (orange, dashed, legend)

Signs (SEE++): HD + = eso (towards the nose); VD + = left eye lower with the right eye fixing,
right eye higher with the left eye fixing; torsion + = incyclo. Tables are in the patient's
view: the patient's right on the right.
Exit codes: 0 ok; 1 a point did not converge (named on stderr); 2 bad input.
)";

std::vector<clinical::HessTarget> read_targets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--targets", "cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_array() || j.empty())
    throw InputError("--targets", path + " must hold a non-empty JSON array of {\"az\", \"el\"}");
  std::vector<clinical::HessTarget> t;
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& x = j[i];
    const std::string where = "--targets " + path + ": /" + std::to_string(i);
    if (!x.is_object() || !x.contains("az") || !x.contains("el") || !x["az"].is_number() || !x["el"].is_number())
      throw InputError(where, "must be {\"az\": deg, \"el\": deg}");
    const double az = x["az"].get<double>(), el = x["el"].get<double>();
    if (std::abs(az) > 45 || std::abs(el) > 45) throw InputError(where, "targets must be within ±45 degrees");
    t.push_back({x.contains("field") && x["field"].is_string() ? x["field"].get<std::string>() : "custom",
                 {deg_to_rad(az), deg_to_rad(el)}});
  }
  return t;
}

double in_units(double rad, bool pd) { return pd ? units::rad_to_pd(rad) : rad_to_deg(rad); }

}  // namespace

int run_hess(const Argv& argv) {
  const Args args(argv, {"--scenario", "--fixing", "--targets", "--units", "--format", "-o", "--overlay"}, {"--json", "--list"});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (args.flag("--list")) {
    for (const auto& id : clinical::builtin_patient_ids()) std::printf("%s\n", id.c_str());
    return 0;
  }
  if (args.positionals().size() != 1) throw InputError("PATIENT", "give exactly one patient file or example id");
  const std::string units_opt = args.value_or("--units", "deg");
  if (units_opt != "deg" && units_opt != "pd") throw InputError("--units", "must be deg or pd");
  const bool pd = units_opt == "pd";
  std::vector<Side> fixing;
  const std::string fix = args.value_or("--fixing", "both");
  if (fix == "right" || fix == "both") fixing.push_back(Side::Right);
  if (fix == "left" || fix == "both") fixing.push_back(Side::Left);
  if (fixing.empty()) throw InputError("--fixing", "must be right, left or both");
  std::optional<reports::ImageFormat> image;
  if (const auto f = args.value("--format")) {
    image = reports::image_format_from_name(*f);
    if (!image) throw InputError("--format", "must be svg, png or pdf");
    if (!args.value("-o")) throw InputError("-o", "is required with --format");
    if (args.flag("--json")) throw InputError("--format", "cannot be combined with --json");
  } else if (args.value("-o")) {
    throw InputError("-o", "needs --format svg|png|pdf");
  } else if (args.value("--overlay")) {
    throw InputError("--overlay", "needs --format svg|png|pdf -o FILE");
  }
  const std::vector<clinical::HessTarget> targets =
      args.value("--targets") ? read_targets(*args.value("--targets")) : clinical::default_hess_targets();

  std::vector<std::string> warnings;
  const clinical::Patient patient = clinical::load_patient(args.positionals()[0], &warnings);
  const std::string scenario = args.value_or("--scenario", "pre-op");
  const clinical::PatientEyes eyes = clinical::build_patient_eyes(patient, scenario);
  for (const auto& w : warnings) std::fprintf(stderr, "eyesim hess: warning: %s\n", w.c_str());

  const std::vector<clinical::HessChart> charts = clinical::compute_hess(eyes, targets, fixing);
  int failed = 0;
  nlohmann::json jcharts = nlohmann::json::array();
  for (const auto& ch : charts) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : ch.points) {
      nlohmann::json jp = {{"field", p.field},
                           {"target", {{"az", rad_to_deg(p.target.az)}, {"el", rad_to_deg(p.target.el)}}},
                           {"reachable", p.reachable},
                           {"converged", p.converged}};
      if (!p.converged) {
        ++failed;
        jp["message"] = p.message;
        std::fprintf(stderr, "eyesim hess: %s eye fixing, target (%.1f, %.1f): %s\n",
                     std::string(side_name(ch.fixing)).c_str(), rad_to_deg(p.target.az), rad_to_deg(p.target.el),
                     p.message.c_str());
        pts.push_back(jp);
        continue;
      }
      jp["intended"] = {{"az", rad_to_deg(p.intended.az)}, {"el", rad_to_deg(p.intended.el)}};
      jp["fixing_eye"] = {{"az", rad_to_deg(p.fixing_eye.gaze.az)}, {"el", rad_to_deg(p.fixing_eye.gaze.el)},
                          {"torsion", rad_to_deg(p.fixing_eye.torsion)}};
      jp["following_eye"] = {{"az", rad_to_deg(p.following_eye.gaze.az)},
                             {"el", rad_to_deg(p.following_eye.gaze.el)},
                             {"torsion", rad_to_deg(p.following_eye.torsion)}};
      jp["deviation"] = {{"hd", rad_to_deg(p.hd)},         {"vd", rad_to_deg(p.vd)},
                         {"torsion", rad_to_deg(p.torsion)}, {"hd_pd", units::rad_to_pd(p.hd)},
                         {"vd_pd", units::rad_to_pd(p.vd)}};
      if (!p.reachable) jp["fixation_error_deg"] = rad_to_deg(p.fixation_error);
      pts.push_back(jp);
    }
    // Squint-angle table: the nine inner-field positions, rows el +15/0/−15, columns az −15/0/+15
    // (patient's view), null where a position was not charted or did not converge.
    nlohmann::json table = nlohmann::json::array();
    for (double el : {15.0, 0.0, -15.0}) {
      nlohmann::json row = nlohmann::json::array();
      for (double az : {-15.0, 0.0, 15.0}) {
        nlohmann::json cell = nullptr;
        for (const auto& p : ch.points)
          if (p.field == "inner" && p.converged && std::abs(rad_to_deg(p.target.az) - az) < 1e-6 &&
              std::abs(rad_to_deg(p.target.el) - el) < 1e-6)
            cell = {{"az", az}, {"el", el}, {"hd", rad_to_deg(p.hd)}, {"vd", rad_to_deg(p.vd)},
                    {"torsion", rad_to_deg(p.torsion)}, {"hd_pd", units::rad_to_pd(p.hd)},
                    {"vd_pd", units::rad_to_pd(p.vd)}, {"reachable", p.reachable}};
        row.push_back(cell);
      }
      table.push_back(row);
    }
    jcharts.push_back({{"fixing", std::string(side_name(ch.fixing))},
                       {"plotted", std::string(side_name(ch.plotted))},
                       {"points", pts},
                       {"squint_table", table}});
  }
  const nlohmann::json doc = {{"patient", patient.id},
                              {"model", eyes.base.name},
                              {"scenario", eyes.scenario},
                              {"innervation_law", "tonic (a0 = 0.1), Listing torsion"},
                              {"charts", jcharts}};
  require_finite_json(doc);
  if (image) {
    reports::HessChartStyle style;
    style.title = patient.name.empty() ? patient.id : patient.name;
    if (eyes.scenario != "pre-op") style.title += " (" + eyes.scenario + ")";
    style.png_scale = 1.5;
    style.label = eyes.scenario;
    style.measured = reports::measured_points(patient);
    if (const auto ov = args.value("--overlay")) {
      const clinical::PatientEyes other = clinical::build_patient_eyes(patient, *ov);
      style.overlay = clinical::compute_hess(other, targets, fixing);
      style.overlay_label = other.scenario;
    }
    write_file_atomically(*args.value("-o"), reports::render_hess_charts(charts, style, *image));
    return failed == 0 ? 0 : 1;
  }
  if (args.flag("--json")) {
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::printf("Hess-Lancaster: patient %s (%s), scenario %s, model %s\n", patient.id.c_str(), patient.name.c_str(),
                eyes.scenario.c_str(), eyes.base.name.c_str());
    std::printf("deviations in %s; HD + eso, VD + = plotted eye lower (R fixing) / higher (L fixing), torsion + incyclo\n",
                pd ? "prism dioptres" : "degrees");
    for (const auto& ch : charts) {
      std::printf("\n%s eye plotted, %s eye fixing — squint-angle table, patient's view (patient's right on the right):\n",
                  ch.plotted == Side::Right ? "Right" : "Left", ch.fixing == Side::Right ? "right" : "left");
      for (double el : {15.0, 0.0, -15.0}) {
        std::string line;
        for (double az : {-15.0, 0.0, 15.0}) {
          char cell[96] = "          (no point)          ";
          for (const auto& p : ch.points) {
            if (p.field != "inner" || std::abs(rad_to_deg(p.target.az) - az) > 1e-6 ||
                std::abs(rad_to_deg(p.target.el) - el) > 1e-6)
              continue;
            if (!p.converged) std::snprintf(cell, sizeof cell, "%-30s", "  not converged");
            else
              std::snprintf(cell, sizeof cell, "HD %+6.1f VD %+6.1f T %+5.1f%s", unsigned_zero(in_units(p.hd, pd), 1),
                            unsigned_zero(in_units(p.vd, pd), 1), unsigned_zero(rad_to_deg(p.torsion), 1), p.reachable ? " " : "*");
          }
          line += std::string("  ") + cell;
        }
        std::printf("  el %+3.0f%s\n", el, line.c_str());
      }
      std::printf("  (columns az -15, 0, +15; * = the fixing eye could not reach the target)\n");
      std::printf("  all points: field  target(az,el)   following eye(az,el,torsion)   HD      VD      T\n");
      for (const auto& p : ch.points) {
        if (!p.converged) {
          std::printf("    %-6s (%+5.1f,%+5.1f)  not converged: %s\n", p.field.c_str(), rad_to_deg(p.target.az),
                      rad_to_deg(p.target.el), p.message.c_str());
          continue;
        }
        std::printf("    %-6s (%+5.1f,%+5.1f)  (%+6.2f,%+6.2f,%+6.2f)        %+6.2f  %+6.2f  %+5.2f%s\n", p.field.c_str(),
                    unsigned_zero(rad_to_deg(p.target.az), 1), unsigned_zero(rad_to_deg(p.target.el), 1),
                    unsigned_zero(rad_to_deg(p.following_eye.gaze.az), 2), unsigned_zero(rad_to_deg(p.following_eye.gaze.el), 2),
                    unsigned_zero(rad_to_deg(p.following_eye.torsion), 2), unsigned_zero(in_units(p.hd, pd), 2),
                    unsigned_zero(in_units(p.vd, pd), 2), unsigned_zero(rad_to_deg(p.torsion), 2),
                    p.reachable ? "" : ("  (fixing eye short by " + fixed(rad_to_deg(p.fixation_error), 2) + " deg)").c_str());
      }
    }
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace eyesim::cli
