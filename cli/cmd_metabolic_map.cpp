// eyesim metabolic-map: the seed's Fig. 4 as data — energy of holding 1 s over an LR × MR grid.
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/engine/atomic_file.hpp"
#include "eyesim/reports/plots.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim metabolic-map [--eye right|left] [--grid N] [--others A]
                            [--model NAME|FILE] [--json | --csv] [--plot FILE.svg|png|pdf]

The OpenEyeSim paper's Fig. 4 as data: for every point of an N × N grid of lateral and medial
rectus activations in [0, 1] (the other four muscles fixed at A, default 0.05), the static
equilibrium pose and the metabolic energy of holding it for 1 s (Umberger 2003). Also the
minimum-effort and minimum-metabolic innervations for -30, 0 and +30 deg of horizontal gaze
(Fick h, +adduction), to mark on the map. Iso-position lines are the level sets of h.

  --grid N     points per axis (2..101, default 21)
  --others A   activation of SR, IR, SO, IO on the grid (default 0.05)
  --json       JSON on stdout; --csv: one line per grid point
  --plot FILE  also draw the map (energy in colour, iso-position lines every 10 deg, the
               minimum-effort and minimum-metabolic marks); the extension picks SVG, PNG or PDF
)";

// The N × N grid of LR, MR activations: equilibrium pose and energy of holding 1 s per point.
nlohmann::json grid_json(const EyeModel& eye, int n, double others, bool progress, int& failed) {
  nlohmann::json grid = nlohmann::json::array();
  FickAngles guess{};
  for (int i = 0; i < n; ++i) {
    FickAngles row_guess = guess;
    for (int j = 0; j < n; ++j) {
      MuscleActivations a;
      for (Muscle m : kAllMuscles) a[m] = others;
      a[Muscle::LR] = static_cast<double>(i) / (n - 1);
      a[Muscle::MR] = static_cast<double>(j) / (n - 1);
      const EquilibriumResult r = solve_equilibrium(eye, a, {}, &row_guess);
      if (!r.converged()) {
        ++failed;
        grid.push_back({{"LR", a[Muscle::LR]}, {"MR", a[Muscle::MR]}, {"status", std::string(status_name(r.status))}});
        continue;
      }
      row_guess = r.pose;
      if (j == 0) guess = r.pose;
      grid.push_back({{"LR", a[Muscle::LR]},
                      {"MR", a[Muscle::MR]},
                      {"status", "converged"},
                      {"h_deg", units::rad_to_deg(r.pose.h)},
                      {"v_deg", units::rad_to_deg(r.pose.v)},
                      {"t_deg", units::rad_to_deg(r.pose.t)},
                      {"energy_J", compute_static_metabolic_rate(eye, r.pose, a)}});
    }
    if (progress && i % (n / 10) == 0)
      std::fprintf(stderr, "metabolic-map: %d/%d rows\n", i + 1, n);
  }
  return grid;
}

// Minimum-effort and minimum-metabolic innervations at -30, 0, +30 deg of horizontal gaze.
nlohmann::json marks_json(const EyeModel& eye) {
  nlohmann::json marks = nlohmann::json::array();
  for (double h : {-30.0, 0.0, 30.0}) {
    for (auto obj : {InnervationObjective::Effort, InnervationObjective::Metabolic}) {
      InnervationOptions o;
      o.objective = obj;
      const InnervationResult r = min_effort_innervation(eye, FickAngles{units::deg_to_rad(h), 0, 0}, o);
      nlohmann::json acts = nlohmann::json::object();
      for (Muscle m : kAllMuscles) acts[std::string(muscle_name(m))] = r.activations[m];
      marks.push_back({{"h_deg", h},
                       {"objective", std::string(objective_name(obj))},
                       {"status", std::string(status_name(r.status))},
                       {"activations", acts},
                       {"energy_J", r.metabolic_rate}});
    }
  }
  return marks;
}

std::string plot_map(const nlohmann::json& grid, const nlohmann::json& marks, int n, Side side,
                     const OculomotorModel& model, double others, reports::ImageFormat format) {
  std::vector<reports::MetabolicMapCell> cells;
  for (const auto& g : grid) {
    const bool ok = g["status"] == "converged";
    cells.push_back({g["LR"].get<double>(), g["MR"].get<double>(), ok ? g["h_deg"].get<double>() : 0.0,
                     ok ? g["energy_J"].get<double>() : 0.0, ok});
  }
  std::vector<reports::MetabolicMapMark> plot_marks;
  for (const auto& mk : marks)
    if (mk["status"] == "solved")
      plot_marks.push_back({mk["activations"]["LR"].get<double>(), mk["activations"]["MR"].get<double>(),
                            mk["objective"].get<std::string>() + " " + fixed(mk["h_deg"].get<double>(), 0) + "°"});
  reports::PlotStyle style;
  style.title = "Metabolic energy of holding 1 s, " + std::string(side_name(side)) + " eye (model " + model.name +
                "), SR/IR/SO/IO at " + fixed(others, 2);
  return reports::render_metabolic_map_plot(cells, n, plot_marks, style, format);
}

void print_csv(const nlohmann::json& grid) {
  std::printf("LR,MR,status,h_deg,v_deg,t_deg,energy_J\n");
  for (const auto& g : grid) {
    if (g["status"] == "converged")
      std::printf("%.6g,%.6g,converged,%.6f,%.6f,%.6f,%.8g\n", g["LR"].get<double>(), g["MR"].get<double>(),
                  g["h_deg"].get<double>(), g["v_deg"].get<double>(), g["t_deg"].get<double>(),
                  g["energy_J"].get<double>());
    else
      std::printf("%.6g,%.6g,%s,,,,\n", g["LR"].get<double>(), g["MR"].get<double>(),
                  g["status"].get<std::string>().c_str());
  }
}

}  // namespace

int run_metabolic_map(const Argv& argv) {
  const Args args(argv, {"--eye", "--grid", "--others", "--model", "--plot"}, {"--json", "--csv"});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positionals().empty()) throw InputError(args.positionals()[0], "unexpected argument");
  if (args.flag("--json") && args.flag("--csv")) throw InputError("--csv", "cannot be combined with --json");
  const Side side = parse_side_option(args, false);
  const double n_real = parse_number_list(args.value_or("--grid", "21"), 1, "--grid")[0];
  if (!(n_real >= 2 && n_real <= 101 && n_real == std::floor(n_real)))
    throw InputError("--grid", "must be a whole number in [2, 101]");
  const int n = static_cast<int>(n_real);
  const double others = parse_number_list(args.value_or("--others", "0.05"), 1, "--others")[0];
  if (!(others >= 0 && others <= 1)) throw InputError("--others", "must be in [0, 1]");
  std::optional<reports::ImageFormat> plot_format;
  if (const auto p = args.value("--plot")) plot_format = plot_format_for(*p, "--plot");
  const OculomotorModel model = load_model_option(args);
  const EyeModel& eye = model.eye(side);

  int failed = 0;
  const nlohmann::json grid = grid_json(eye, n, others, !args.flag("--json") && !args.flag("--csv") && n >= 41, failed);
  const nlohmann::json marks = marks_json(eye);
  const nlohmann::json doc = {{"eye", std::string(side_name(side))}, {"model", model.name},
                              {"hold_s", 1.0},                      {"others_activation", others},
                              {"grid_points", n},                   {"grid", grid},
                              {"minimum_effort", marks}};
  require_finite_json(doc);
  if (plot_format)
    write_file_atomically(*args.value("--plot"), plot_map(grid, marks, n, side, model, others, *plot_format));
  if (args.flag("--csv")) {
    print_csv(grid);
  } else if (args.flag("--json")) {
    std::printf("%s\n", doc.dump(1).c_str());
  } else {
    std::printf("metabolic map, %s eye, %d x %d grid, others at %.3f: %d points did not converge\n",
                std::string(side_name(side)).c_str(), n, n, others, failed);
    std::printf("minimum-effort and minimum-metabolic innervations (energy for 1 s):\n");
    for (const auto& mk : marks)
      std::printf("  h %+5.0f deg  %-9s  LR %.3f  MR %.3f  %.4f J  %s\n", mk["h_deg"].get<double>(),
                  mk["objective"].get<std::string>().c_str(), mk["activations"]["LR"].get<double>(),
                  mk["activations"]["MR"].get<double>(), mk["energy_J"].get<double>(),
                  mk["status"].get<std::string>().c_str());
    std::printf("use --json or --csv for the grid\n");
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace eyesim::cli
