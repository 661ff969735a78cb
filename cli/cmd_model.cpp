// eyesim model show: the muscle table of both eyes and derived primary-position values.
#include <cstdio>

#include "commands.hpp"
#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/muscle.hpp"
#include "eyesim/engine/muscle_path.hpp"
#include "eyesim/engine/units.hpp"
#include "output.hpp"

namespace eyesim::cli {
namespace {

constexpr const char* kHelp = R"(Usage: eyesim model show [--model NAME|FILE] [--json]
       eyesim model list

show: the muscle table of both eyes (origin, pulley, insertion in mm in each eye's orbit
frame, with head-frame axes: x patient's right, y forward, z up; the left eye is the mirror
image of the right), the muscle parameters, and derived primary-position values: path
length, normalised fibre length l/l0, passive tension and moment-arm vector.
list: the built-in model names.

  --model M   built-in model name (default openeyesim-2016), a model .json file or an OpenSim
              .osim model (docs/interop.md)
  --json      machine-readable output on stdout
)";

nlohmann::json vec_mm(const Vec3& p) { return {units::m_to_mm(p.x()), units::m_to_mm(p.y()), units::m_to_mm(p.z())}; }

nlohmann::json eye_json(const EyeModel& eye) {
  PerMuscle<MusclePath> paths;
  compute_muscle_paths(eye, FickAngles{}, false, paths);
  nlohmann::json muscles = nlohmann::json::object();
  for (Muscle m : kAllMuscles) {
    const MuscleParameters& p = eye.muscles[m];
    const MuscleTension passive = compute_muscle_tension(p, paths[m].length, 0.0);
    muscles[std::string(muscle_name(m))] = {
        {"origin_mm", vec_mm(p.p_OOri)},
        {"pulley_mm", vec_mm(p.p_OPul)},
        {"insertion_mm", vec_mm(p.p_EIns)},
        {"optimal_fiber_length_mm", units::m_to_mm(p.optimal_fiber_length)},
        {"tendon_slack_length_mm", units::m_to_mm(p.tendon_slack_length)},
        {"max_isometric_force_g", units::N_to_gf(p.max_isometric_force)},
        {"max_contraction_velocity_lopt_per_s", p.max_contraction_velocity},
        {"activation_cap", p.activation_cap},
        {"primary",
         {{"path_length_mm", units::m_to_mm(paths[m].length)},
          {"l_norm", passive.norm_fiber_length},
          {"passive_tension_g", units::N_to_gf(passive.tension)},
          {"moment_arm_mm", vec_mm(paths[m].moment_arm_O)},
          {"wraps", paths[m].wraps},
          {"arc_of_contact_deg", units::rad_to_deg(paths[m].arc_of_contact)}}}};
  }
  return {{"side", std::string(side_name(eye.side))},
          {"globe_radius_mm", units::m_to_mm(eye.globe_radius)},
          {"globe_mass_g", units::kg_to_g(eye.globe_mass)},
          {"tissue", {{"k_linear_Nm_per_rad", eye.tissue.k_linear},
                      {"k_cubic_Nm_per_rad3", eye.tissue.k_cubic},
                      {"viscosity_Nms_per_rad", eye.tissue.viscosity}}},
          {"activation_time_constant_ms", units::s_to_ms(eye.activation_time_constant)},
          {"deactivation_time_constant_ms", units::s_to_ms(eye.deactivation_time_constant)},
          {"muscles", muscles}};
}

void print_eye(const nlohmann::json& e) {
  std::printf("\n%s eye (globe radius %.2f mm, mass %.2f g)\n", e["side"].get<std::string>().c_str(),
              e["globe_radius_mm"].get<double>(), e["globe_mass_g"].get<double>());
  std::printf("muscle  origin_mm                 pulley_mm                 insertion_mm              "
              "l_opt  l_ts   F_max_g  v_max\n");
  auto v3 = [](const nlohmann::json& a) {
    char b[64];
    std::snprintf(b, sizeof b, "(%6.2f, %6.2f, %6.2f)", unsigned_zero(a[0].get<double>(), 2),
                  unsigned_zero(a[1].get<double>(), 2), unsigned_zero(a[2].get<double>(), 2));
    return std::string(b);
  };
  for (Muscle m : kAllMuscles) {
    const auto& j = e["muscles"][std::string(muscle_name(m))];
    std::printf("%-6s  %-24s  %-24s  %-24s  %5.2f  %5.2f  %7.2f  %5.2f\n", std::string(muscle_name(m)).c_str(),
                v3(j["origin_mm"]).c_str(), v3(j["pulley_mm"]).c_str(), v3(j["insertion_mm"]).c_str(),
                j["optimal_fiber_length_mm"].get<double>(), j["tendon_slack_length_mm"].get<double>(),
                j["max_isometric_force_g"].get<double>(), j["max_contraction_velocity_lopt_per_s"].get<double>());
  }
  std::printf("primary position:\nmuscle  length_mm  l/l0    passive_g  moment_arm_mm (x, y, z)    wraps  arc_deg\n");
  for (Muscle m : kAllMuscles) {
    const auto& j = e["muscles"][std::string(muscle_name(m))]["primary"];
    std::printf("%-6s  %9.2f  %5.3f  %9.2f  %-25s  %-5s  %7.2f\n", std::string(muscle_name(m)).c_str(),
                j["path_length_mm"].get<double>(), j["l_norm"].get<double>(), j["passive_tension_g"].get<double>(),
                v3(j["moment_arm_mm"]).c_str(), j["wraps"].get<bool>() ? "yes" : "no",
                j["arc_of_contact_deg"].get<double>());
  }
}

}  // namespace

int run_model(const Argv& argv) {
  const Args args(argv, {"--model"}, {"--json"});
  if (args.flag("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  const auto& pos = args.positionals();
  if (pos.empty()) throw InputError("model", "needs a subcommand: show or list");
  if (pos.size() > 1) throw InputError(pos[1], "unexpected argument");
  if (pos[0] == "list") {
    for (const auto& n : builtin_model_names()) std::printf("%s\n", n.c_str());
    return 0;
  }
  if (pos[0] != "show") throw InputError(pos[0], "unknown model subcommand (use show or list)");
  const OculomotorModel model = load_model_option(args);
  nlohmann::json j = {{"model", model.name},
                      {"description", model.description},
                      {"source", model.source},
                      {"interpupillary_distance_mm", units::m_to_mm(model.interpupillary_distance)},
                      {"notes", model.notes},
                      {"eyes", {{"right", eye_json(model.right)}, {"left", eye_json(model.left)}}}};
  require_finite_json(j);
  if (args.flag("--json")) {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("model %s: %s\nsource: %s\ninterpupillary distance %.1f mm\n", model.name.c_str(),
              model.description.c_str(), model.source.c_str(), units::m_to_mm(model.interpupillary_distance));
  // A patient's eyes (e.g. exported and re-imported as .osim) need not be mirror images.
  bool mirrored = model.left.globe_radius == model.right.globe_radius;
  for (Muscle mu : kAllMuscles) {
    const MuscleParameters &r = model.right.muscles[mu], &l = model.left.muscles[mu];
    mirrored = mirrored && l.p_OOri == mirror_to_left(r.p_OOri) && l.p_OPul == mirror_to_left(r.p_OPul) &&
               l.p_EIns == mirror_to_left(r.p_EIns);
  }
  std::printf("frame: each eye's orbit frame, origin at its globe centre, axes x patient's right, "
              "y forward, z up (mm); %s\n",
              mirrored ? "the left eye is the mirror image of the right" : "each eye has its own geometry");
  print_eye(j["eyes"]["right"]);
  print_eye(j["eyes"]["left"]);
  if (!model.notes.empty()) {
    std::printf("\nnotes:\n");
    for (const auto& n : model.notes) std::printf("  - %s\n", n.c_str());
  }
  return 0;
}

}  // namespace eyesim::cli
