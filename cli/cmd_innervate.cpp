// eyesim innervate: the minimum-effort innervation that holds one eye at a gaze direction.
#include <cstdio>

#include "commands.hpp"
#include "eyesim/engine/innervation.hpp"
#include "eyesim/engine/units.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim innervate --gaze AZ,EL [--eye right|left] [--torsion listing|free|DEG]
                        [--objective effort|weighted|tonic|metabolic] [--weights LR=w,...]
                        [--tonic A0] [--solver auto|active-set|ipopt] [--model NAME|FILE] [--json]

The activations (0..cap) that hold one eye at a gaze direction with least effort, subject to
static equilibrium of muscles and orbital tissue at that pose.

  --gaze AZ,EL      gaze direction in degrees in the head frame (az +patient's right, el +up)
  --eye SIDE        right (default) or left
  --torsion T       listing (default: Listing's law), free (the torsion that minimises the
                    objective), or a Fick torsion in degrees (+intorsion)
  --objective O     effort = sum a^2 (default); weighted = sum w a^2 (--weights, all six);
                    tonic = sum (a - A0)^2 (--tonic, default 0.1); metabolic = Umberger heat rate
  --solver S        auto (active-set QP for quadratic objectives, Ipopt for metabolic),
                    active-set, or ipopt (the solver of record, ~5 ms)
  --model M         built-in model name, model .json file or OpenSim .osim model
  --json            machine-readable output

An unreachable target (e.g. a muscle's cap too low) is reported with status "unreachable"
and the nearest reachable pose: the most eccentric reachable pose on the straight path from
primary position to the target (exit code 1).
)";

FickAngles deg3(const FickAngles& q) {
  return {units::rad_to_deg(q.h), units::rad_to_deg(q.v), units::rad_to_deg(q.t)};
}

InnervationOptions parse_law(const Args& args) {
  InnervationOptions opt;
  if (const auto o = args.value("--objective")) {
    const auto obj = objective_from_name(*o);
    if (!obj) throw InputError("--objective", "must be effort, weighted, tonic or metabolic, got \"" + *o + "\"");
    opt.objective = *obj;
  }
  if (const auto w = args.value("--weights")) {
    if (opt.objective != InnervationObjective::Weighted) throw InputError("--weights", "needs --objective weighted");
    const MuscleActivations weights = parse_muscle_values(*w, "--weights", 1e-6, 1e6);
    opt.weights = weights;
  } else if (opt.objective == InnervationObjective::Weighted) {
    throw InputError("--weights", "is required with --objective weighted");
  }
  if (const auto t = args.value("--tonic")) {
    if (opt.objective != InnervationObjective::Tonic) throw InputError("--tonic", "needs --objective tonic");
    opt.tonic_level = parse_number_list(*t, 1, "--tonic")[0];  // its range is the solver's to check
  }
  if (const auto s = args.value("--solver")) {
    if (*s == "auto") opt.solver = InnervationSolver::Auto;
    else if (*s == "active-set") opt.solver = InnervationSolver::ActiveSet;
    else if (*s == "ipopt") opt.solver = InnervationSolver::Ipopt;
    else throw InputError("--solver", "must be auto, active-set or ipopt, got \"" + *s + "\"");
  }
  return opt;
}

nlohmann::json innervation_json(const OculomotorModel& model, Side side, const std::array<double, 2>& gaze_deg,
                                const std::string& torsion, const InnervationOptions& opt, const InnervationResult& r) {
  const GazeDirection achieved = gaze_from_fick(side, r.pose);
  nlohmann::json acts = nlohmann::json::object(), tens = nlohmann::json::object();
  for (Muscle m : kAllMuscles) {
    acts[std::string(muscle_name(m))] = r.activations[m];
    tens[std::string(muscle_name(m))] = units::N_to_gf(r.tensions[m]);
  }
  const FickAngles td = deg3(r.target), pd = deg3(r.pose);
  nlohmann::json j = {{"eye", std::string(side_name(side))},
                      {"model", model.name},
                      {"status", std::string(status_name(r.status))},
                      {"objective", std::string(objective_name(opt.objective))},
                      {"torsion_rule", torsion},
                      {"target", {{"az", gaze_deg[0]}, {"el", gaze_deg[1]}, {"t", td.t}, {"h", td.h}, {"v", td.v}}},
                      {"pose",
                       {{"h", pd.h}, {"v", pd.v}, {"t", pd.t}, {"az", units::rad_to_deg(achieved.az)},
                        {"el", units::rad_to_deg(achieved.el)}}},
                      {"activations", acts},
                      {"tensions_g", tens},
                      {"residual_Nm", r.residual},
                      {"metabolic_W", r.metabolic_rate},
                      {"objective_value", r.objective},
                      {"solver", r.solver},
                      {"solver_status", r.solver_status},
                      {"iterations", r.iterations},
                      {"solve_us", units::s_to_us(r.solve_seconds)}};
  if (r.status == InnervationStatus::Unreachable) {
    j["reach_fraction"] = r.reach_fraction;
    j["has_nearest"] = r.has_nearest;
  }
  return j;
}

void print_innervation(const OculomotorModel& model, Side side, const std::string& torsion, const InnervationOptions& opt,
                       const InnervationResult& r) {
  const GazeDirection achieved = gaze_from_fick(side, r.pose);
  const FickAngles td = deg3(r.target), pd = deg3(r.pose);
  std::printf("eye %s, model %s, objective %s, torsion %s: %s (%s, %s, %d iterations, %.1f us)\n",
              std::string(side_name(side)).c_str(), model.name.c_str(), std::string(objective_name(opt.objective)).c_str(),
              torsion.c_str(), std::string(status_name(r.status)).c_str(), r.solver.c_str(), r.solver_status.c_str(),
              r.iterations, units::s_to_us(r.solve_seconds));
  std::printf("target (Fick, deg): h %+.3f v %+.3f t %+.3f\n", td.h, td.v, td.t);
  std::printf("pose   (Fick, deg): h %+.3f v %+.3f t %+.3f   gaze az %+.3f el %+.3f\n", pd.h, pd.v, pd.t,
              units::rad_to_deg(achieved.az), units::rad_to_deg(achieved.el));
  if (r.status == InnervationStatus::Unreachable)
    std::printf("UNREACHABLE: %s (%.1f %% of the way from primary position)\n",
                r.has_nearest ? "pose above is the nearest reachable one" : "no reachable pose found",
                100 * r.reach_fraction);
  std::printf("residual %.2e N·m, metabolic rate %.4f W\n\nmuscle  activation  tension_g\n", r.residual,
              r.metabolic_rate);
  for (Muscle m : kAllMuscles)
    std::printf("%-6s  %10.4f  %9.2f\n", std::string(muscle_name(m)).c_str(), r.activations[m],
                units::N_to_gf(r.tensions[m]));
}

}  // namespace

int run_innervate(const Argv& argv) {
  const Args args(argv, {"--gaze", "--eye", "--torsion", "--objective", "--weights", "--tonic", "--solver", "--model"},
                  {"--json"});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positionals().empty()) throw InputError(args.positionals()[0], "unexpected argument");
  const std::array<double, 2> gaze_deg = parse_gaze_option_deg(args);
  const GazeDirection gaze{units::deg_to_rad(gaze_deg[0]), units::deg_to_rad(gaze_deg[1])};
  const Side side = parse_side_option(args, false);

  const InnervationOptions opt = parse_law(args);
  TorsionRule rule = TorsionRule::Listing;
  double fixed_t = 0;
  const std::string torsion = args.value_or("--torsion", "listing");
  if (torsion == "free") rule = TorsionRule::Free;
  else if (torsion != "listing") {
    rule = TorsionRule::Fixed;
    fixed_t = units::deg_to_rad(parse_number_list(torsion, 1, "--torsion")[0]);
    if (std::abs(fixed_t) > units::deg_to_rad(30)) throw InputError("--torsion", "must be within ±30 degrees");
  }
  const OculomotorModel model = load_model_option(args);
  const EyeModel& eye = model.eye(side);

  const InnervationResult r = with_option_names({{"tonic_level", "--tonic"}, {"solver", "--solver"}},
                                                [&] { return innervate_gaze(eye, gaze, rule, opt, fixed_t); });
  const nlohmann::json j = innervation_json(model, side, gaze_deg, torsion, opt, r);
  require_finite_json(j);
  if (args.flag("--json")) std::printf("%s\n", j.dump(2).c_str());
  else print_innervation(model, side, torsion, opt, r);
  if (r.status == InnervationStatus::Solved) return 0;
  std::fprintf(stderr, "eyesim innervate: %s: %s\n", std::string(status_name(r.status)).c_str(), r.solver_status.c_str());
  return 1;
}

}  // namespace eyesim::cli
