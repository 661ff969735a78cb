// eyesim statics: the equilibrium pose of one eye for a given activation vector.
#include <cstdio>

#include "commands.hpp"
#include "eyesim/engine/units.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim statics --activation LR=a,MR=a,SR=a,IR=a,SO=a,IO=a
                      [--eye right|left] [--model NAME|FILE] [--json]

Static equilibrium of one eye: the pose at which the six muscle moments and the
orbital-tissue moment cancel, for fixed activations (0 = relaxed, 1 = fully innervated).

  --activation LIST  all six muscles, each in [0, 1], e.g.
                     LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1
  --eye SIDE         right (default) or left
  --model M          built-in model name (default openeyesim-2016), a model .json file or an
                     OpenSim .osim model
  --json             machine-readable output on stdout

Pose: anatomical Fick angles h (+adduction), v (+elevation), t (+intorsion) in degrees,
the same meaning for both eyes, and the gaze direction az (+patient's right), el (+up)
in the head frame. Moment arms are torque per unit tension in mm, in head-frame axes
(x patient's right, y forward, z up).
Exit codes: 0 converged, 1 the solver did not converge (the last iterate is printed),
2 bad input.
)";

}  // namespace

int run_statics(const Argv& argv) {
  const Args args(argv, {"--activation", "--eye", "--model"}, {"--json"});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positionals().empty()) throw InputError(args.positionals()[0], "unexpected argument");
  const auto act = args.value("--activation");
  if (!act) throw InputError("--activation", "is required (e.g. LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1)");
  const MuscleActivations a = parse_activations(*act, "--activation");
  const Side side = parse_side_option(args, false);
  const OculomotorModel model = load_model_option(args);

  const EquilibriumResult r = solve_equilibrium(model, side, a);
  const nlohmann::json j = equilibrium_json(model, side, r);
  require_finite_json(j);
  if (args.flag("--json")) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    using units::rad_to_deg;
    std::printf("eye %s, model %s: %s after %d iterations, residual %.2e N·m%s\n",
                std::string(side_name(side)).c_str(), model.name.c_str(),
                std::string(status_name(r.status)).c_str(), r.iterations, r.residual,
                r.stable ? "" : " (UNSTABLE equilibrium)");
    std::printf("pose (Fick, deg): h %+.3f (%s)  v %+.3f (%s)  t %+.3f (%s)\n", rad_to_deg(r.pose.h),
                r.pose.h >= 0 ? "adduction" : "abduction", rad_to_deg(r.pose.v),
                r.pose.v >= 0 ? "elevation" : "depression", rad_to_deg(r.pose.t),
                r.pose.t >= 0 ? "intorsion" : "extorsion");
    std::printf("gaze (head frame, deg): az %+.3f  el %+.3f\n", rad_to_deg(r.gaze.az), rad_to_deg(r.gaze.el));
    std::printf("orbital tissue: %.3f deg from primary, %.3f g at the globe surface\n",
                rad_to_deg(r.tissue.angle),
                units::N_to_gf(r.tissue.torque_magnitude / model.eye(side).globe_radius));
    std::printf("\nmuscle  activation  tension_g  length_mm  l/l0    moment_arm_mm (x, y, z)      wraps\n");
    for (Muscle m : kAllMuscles) {
      const MuscleState& s = r.muscles[m];
      const Vec3 ma = units::m_to_mm(1.0) * s.path.moment_arm_O;
      std::printf("%-6s  %10.3f  %9.2f  %9.2f  %5.3f   (%+6.2f, %+6.2f, %+6.2f)   %s\n",
                  std::string(muscle_name(m)).c_str(), s.activation, units::N_to_gf(s.tension.tension),
                  units::m_to_mm(s.path.length), s.tension.norm_fiber_length, ma.x(), ma.y(), ma.z(),
                  s.path.wraps ? "yes" : "no");
    }
  }
  if (!r.converged()) {
    std::fprintf(stderr, "eyesim statics: the equilibrium solver stopped: %s (residual %.2e N·m)\n",
                 std::string(status_name(r.status)).c_str(), r.residual);
    return 1;
  }
  return 0;
}

}  // namespace eyesim::cli
