// eyesim simulate: forward dynamics of both eyes under gaze commands, saccades or noise.
#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/clinical/service_simulate.hpp"
#include "eyesim/engine/atomic_file.hpp"
#include "eyesim/engine/units.hpp"
#include "eyesim/reports/plots.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

using units::deg_to_rad;

constexpr const char* kHelp = R"(Usage: eyesim simulate (--saccade AZ,EL | --pursuit AZ,EL | --steps FILE | --sequence fig8|fig9 |
                        --hold AZ,EL | --firing-rate FILE | --excitations FILE.sto |
                        --activations FILE.sto) [--initial-state FILE.sto] [--speed DPS]
                       [--from AZ,EL] [--eyes both|right|left] [--duration S] [--rate HZ]
                       [--noise SIGMA] [--noise-cutoff HZ] [--seed N] [--accuracy A]
                       [--integrator ros2|cpodes|rkm|see2] [--model NAME|FILE | --patient P [--scenario S]]
                       [--format csv|json|sto] [-o FILE] [--plot FILE.svg|png|pdf]

Forward dynamics of the eyes under yoked gaze commands; each command's excitations
come from the clinic's innervation law (tonic, Listing torsion) for that gaze. The plant starts
settled at the first command.

  --saccade AZ,EL   pulse-step saccade from --from (default 0,0) at t = 10 ms: a burst whose
                    height saturates with the amplitude, 1 - exp(-A/9 deg); each eye's pulse width
                    (and a small correction across the saccade) is solved so that it stops on the
                    target (docs/model.md, Saccades)
  --pursuit AZ,EL   smooth pursuit: the gaze command moves from --from (default 0,0) to AZ,EL at
                    --speed DPS (default 20 deg/s, 1..100), starting at t = 50 ms
  --steps FILE      JSON [{"t": s, "az": deg, "el": deg, "ramp": false}, ...]: steps, or ramps
                    (smooth pursuit) from the previous keyframe when "ramp" is true
  --sequence S      the OpenEyeSim paper's sequences: fig8 (steps [0,0], [12,6], [-18,-6],
                    [24,0], [0,0] every 0.5 s) or fig9 (ramps [0,0], [12,-12], [-18,-6], [24,-6], [0,0])
  --hold AZ,EL      hold one gaze (with --noise: ocular microtremor)
  --firing-rate F   the seed's protocol: CSV "time_s,rate_hz" of the right LR's motoneuron, turned
                    into activation by eq. 7, (rate - 200 Hz)/400 Hz; every other muscle at 0.05
                    (data/firing-rates/lr-13deg.csv and lr-22deg.csv ship with eyesim)
  --excitations F   OpenSim storage file of muscle excitations over time (interpolated linearly):
                    columns named as the .osim model's muscles (e.g. r_Lateral_Rectus) or
                    right_LR ... left_IO; an eye without columns gets the other eye's (conjugate)
  --activations F   the same for activations, applied directly (no activation dynamics; ros2)
  --initial-state F start from the first row of a states .sto (pose and activations, at rest)
                    instead of settled at the first command
  --patient P       move a patient's eyes (file or example id; --scenario adds a surgical plan):
                    each eye gets the commands of its healthy reference routed through its palsy,
                    Duane or INO innervation, as in the Hess procedure
  --distance M      fixation distance [m] for --hold/--steps targets (default: infinity)
  --noise SIGMA     add band-limited Gaussian activation noise of this std (e.g. 0.01)
  --noise-cutoff F  its low-pass corner (default 80 Hz); --seed N (default 1) makes it repeatable
  --integrator I    ros2 (default: the engine's Rosenbrock-W integrator), or Simbody's
                    cpodes, rkm (Runge-Kutta-Merson), see2 (semi-explicit Euler)
  --accuracy A      integrator relative accuracy (default 3e-3 for ros2, 1e-4 for Simbody's)
  --duration S      simulated time (default 0.5 s; sequences: their length + 0.5 s)
  --rate HZ         output samples per second (default 1000)
  --format F        csv (default), json or sto (OpenSim storage, degrees)
  -o FILE           write there (atomically) instead of stdout
  --plot FILE       also draw the run (pose, angular speed, activations against time, as in the
                    paper's Figs. 8-10); the extension picks SVG, PNG or PDF

With a .osim model, --format sto names the columns as OpenSim does (<joint>/<coordinate>/value and
/speed in rad, <muscle>/activation; inDegrees=no), so OpenSim loads the trajectory as states.
CSV columns: time_s, then per eye <eye>_h_deg, <eye>_v_deg, <eye>_t_deg, <eye>_speed_dps,
<eye>_<M>_activation, <eye>_<M>_tension_g (M = LR, MR, SR, IR, SO, IO), <eye>_metabolic_W.
Exit codes: 0 ok; 1 the integrator failed (stderr says at what time); 2 bad input.
)";

constexpr const char* kInputs[] = {"--saccade", "--pursuit", "--steps", "--sequence", "--hold", "--firing-rate",
                                   "--excitations", "--activations"};

GazeDirection gaze_option(const Args& args, const std::string& name, const std::string& fallback) {
  const auto v = parse_number_list(args.value_or(name, fallback), 2, name);
  const GazeDirection g{deg_to_rad(v[0]), deg_to_rad(v[1])};
  clinical::check_simulation_gaze(g, name);
  return g;
}

// One number; its range is the request's to check (clinical::run_simulate_request).
std::optional<double> number_option(const Args& args, const std::string& name) {
  if (!args.value(name)) return std::nullopt;
  return parse_number_list(*args.value(name), 1, name)[0];
}

std::string describe_input(const Args& args) {
  for (const char* o : kInputs)
    if (const auto v = args.value(o)) {
      std::string d = std::string(o) + " " + *v;
      if (std::string(o) == "--saccade" || std::string(o) == "--pursuit")
        d = "--from " + args.value_or("--from", "0,0") + " " + d;
      if (std::string(o) == "--pursuit") d += " --speed " + args.value_or("--speed", "20");
      if (args.value("--noise")) d += " --noise " + *args.value("--noise");
      return d;
    }
  return "";
}

// A storage file named by a command-line option: errors name the option as well as the file.
StorageTable read_storage_option(const std::string& option, const std::string& path) {
  try {
    return read_storage_file(path);
  } catch (const InputError& e) {
    throw InputError(option + " " + e.where(), e.reason());
  }
}

IntegratorKind parse_integrator(const std::string& name) {
  if (name == "ros2") return IntegratorKind::Rosenbrock;
  if (name == "rkm") return IntegratorKind::RungeKuttaMerson;
  if (name == "cpodes") return IntegratorKind::CPodes;
  if (name == "see2") return IntegratorKind::SemiExplicitEuler2;
  throw InputError("--integrator", "must be ros2, cpodes, rkm or see2");
}

clinical::SimulationInput parse_input(const Args& args) {
  if (args.value("--saccade")) return clinical::SaccadeInput{gaze_option(args, "--from", "0,0"), gaze_option(args, "--saccade", "")};
  if (args.value("--pursuit"))
    return clinical::PursuitInput{gaze_option(args, "--from", "0,0"), gaze_option(args, "--pursuit", ""),
                                  deg_to_rad(number_option(args, "--speed").value_or(20))};
  if (const auto x = args.value("--excitations") ? args.value("--excitations") : args.value("--activations")) {
    const std::string option = args.value("--activations") ? "--activations" : "--excitations";
    return clinical::StorageInput{read_storage_option(option, *x), option == "--activations", option + " " + *x};
  }
  if (const auto f = args.value("--firing-rate")) return clinical::FiringRateInput{load_firing_rate_csv(*f)};
  clinical::GazeSequenceInput g;
  if (const auto s = args.value("--steps")) g.keys = clinical::parse_gaze_keyframes_json(read_text_file(*s, "--steps"), "--steps " + *s);
  else if (const auto q = args.value("--sequence"))
    g.keys = with_option_names({{"sequence", "--sequence"}}, [&] { return clinical::seed_gaze_sequence(*q); });
  else g.keys = {{0, gaze_option(args, "--hold", ""), false}};
  g.distance = number_option(args, "--distance").value_or(0);
  return g;
}

// The request of the command line, everything but the plant; checked before any work.
clinical::SimulateRequest parse_request(const Args& args) {
  int inputs = 0;
  for (const char* o : kInputs) inputs += !!args.value(o);
  if (inputs != 1)
    throw InputError("--saccade", "give exactly one of --saccade, --pursuit, --steps, --sequence, --hold, --firing-rate, "
                                  "--excitations, --activations");
  if (args.value("--speed") && !args.value("--pursuit")) throw InputError("--speed", "needs --pursuit");
  if (args.value("--patient") && args.value("--model")) throw InputError("--patient", "cannot be combined with --model");
  if (args.value("--scenario") && !args.value("--patient")) throw InputError("--scenario", "needs --patient");
  clinical::SimulateRequest rq;
  const std::string eyes = args.value_or("--eyes", "both");
  if (eyes != "both" && eyes != "right" && eyes != "left") throw InputError("--eyes", "must be both, right or left");
  rq.options.simulate_right = eyes != "left";
  rq.options.simulate_left = eyes != "right";
  rq.options.integrator = parse_integrator(args.value_or("--integrator", "ros2"));
  rq.options.accuracy = number_option(args, "--accuracy");
  rq.rate = number_option(args, "--rate").value_or(1000);
  rq.duration = number_option(args, "--duration");
  if (const auto sigma = number_option(args, "--noise")) {
    const double seed = number_option(args, "--seed").value_or(1);
    if (!(seed >= 0 && seed <= 4e9 && seed == std::floor(seed))) throw InputError("--seed", "must be a whole number in [0, 4e9]");
    rq.noise = clinical::NoiseInput{*sigma, number_option(args, "--noise-cutoff").value_or(80), static_cast<unsigned>(seed)};
  }
  if (const auto f = args.value("--initial-state")) {
    rq.initial_state = read_storage_option("--initial-state", *f);
    rq.initial_state_source = "--initial-state " + *f;
  }
  rq.input = parse_input(args);
  return rq;
}

// The request's field names as this command's options (errors must name what the user typed).
const std::map<std::string, std::string> kFieldOptions = {
    {"rate", "--rate"},         {"duration", "--duration"},     {"noise", "--noise"},
    {"noise_cutoff", "--noise-cutoff"}, {"speed", "--speed"},   {"distance", "--distance"},
    {"integrator", "--integrator"}, {"accuracy", "--accuracy"}, {"prescribed_activations", "--activations"}};

}  // namespace

int run_simulate(const Argv& argv) {
  const Args args(argv,
                  {"--saccade", "--pursuit", "--speed", "--steps", "--sequence", "--hold", "--firing-rate", "--excitations", "--activations", "--initial-state", "--distance", "--from", "--eyes", "--duration", "--rate", "--noise",
                   "--noise-cutoff", "--seed", "--accuracy", "--integrator", "--model", "--patient", "--scenario", "--format", "-o", "--plot"},
                  {});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positionals().empty()) throw InputError(args.positionals()[0], "unexpected argument");
  const std::string format = args.value_or("--format", "csv");
  if (format != "csv" && format != "json" && format != "sto") throw InputError("--format", "must be csv, json or sto");
  std::optional<reports::ImageFormat> plot_format;
  if (const auto p = args.value("--plot")) plot_format = plot_format_for(*p, "--plot");
  clinical::SimulateRequest rq = parse_request(args);
  if (const auto p = args.value("--patient")) rq.patient = clinical::load_patient_input(*p);
  else rq.model = load_model_option(args);
  rq.scenario = args.value_or("--scenario", "pre-op");
  rq.progress = [](const std::string& s) { std::fprintf(stderr, "simulate: %s\n", s.c_str()); };

  const clinical::SimulateResult r = with_option_names(kFieldOptions, [&] { return clinical::run_simulate_request(rq); });
  if (r.failed_at) {
    std::fprintf(stderr, "eyesim simulate: the integrator failed at t = %.6f s\n", *r.failed_at);
    return 1;
  }
  const std::string out = clinical::write_trajectory(
      r, format == "json" ? clinical::TrajectoryFormat::Json
                          : (format == "sto" ? clinical::TrajectoryFormat::Sto : clinical::TrajectoryFormat::Csv));
  if (plot_format) {
    reports::PlotStyle style;
    style.title = "eyesim simulate " + describe_input(args) +
                  (r.patient ? " (patient " + *args.value("--patient") + ")" : " (model " + r.model.name + ")");
    write_file_atomically(*args.value("--plot"),
                          reports::render_trajectory_plot(r.trajectory, r.simulate_right, r.simulate_left, style, *plot_format));
  }
  if (const auto path = args.value("-o")) write_file_atomically(*path, out);
  else std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace eyesim::cli
