#include "output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/load_model.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::cli {
namespace {
std::string fixed_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
}  // namespace

MuscleActivations parse_activations(const std::string& text, const std::string& option) {
  return parse_muscle_values(text, option, 0.0, 1.0);
}

std::vector<double> parse_number_list(const std::string& text, size_t count, const std::string& option) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string token = text.substr(start, end - start);
    try {
      size_t used = 0;
      const double x = std::stod(token, &used);
      if (used != token.size() || !std::isfinite(x)) throw std::invalid_argument("bad");
      out.push_back(x);
    } catch (const std::exception&) {
      throw InputError(option, "expected a number, got \"" + token + "\"");
    }
    start = end + 1;
  }
  if (out.size() != count)
    throw InputError(option, "expected " + std::to_string(count) + " comma-separated numbers, got " +
                                 std::to_string(out.size()));
  return out;
}

MuscleActivations parse_muscle_values(const std::string& text, const std::string& option, double lo, double hi) {
  MuscleActivations a;
  std::set<Muscle> seen;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string token = text.substr(start, end - start);
    const size_t eq = token.find('=');
    if (eq == std::string::npos)
      throw InputError(option, "expected MUSCLE=VALUE, got \"" + token + "\"");
    const std::string name = token.substr(0, eq), value = token.substr(eq + 1);
    const auto m = muscle_from_name(name);
    if (!m) throw InputError(option, "unknown muscle \"" + name + "\" (use LR, MR, SR, IR, SO, IO)");
    if (seen.count(*m)) throw InputError(option, "muscle " + name + " given twice");
    double x;
    try {
      size_t used = 0;
      x = std::stod(value, &used);
      if (used != value.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(option, name + " must be a number, got \"" + value + "\"");
    }
    if (!(x >= lo && x <= hi))
      throw InputError(option, name + " must be in [" + fixed_g(lo) + ", " + fixed_g(hi) + "], got " + value);
    a[*m] = x;
    seen.insert(*m);
    start = end + 1;
  }
  for (Muscle m : kAllMuscles)
    if (!seen.count(m)) throw InputError(option, "missing muscle " + std::string(muscle_name(m)));
  return a;
}

OculomotorModel load_model_option(const Args& args) { return load_model(args.value_or("--model", "")); }

Side parse_side_option(const Args& args, bool required) {
  const auto v = args.value("--eye");
  if (!v) {
    if (required) throw InputError("--eye", "is required (right or left)");
    return Side::Right;
  }
  const auto s = side_from_name(*v);
  if (!s) throw InputError("--eye", "must be right or left, got \"" + *v + "\"");
  return *s;
}

nlohmann::json muscle_state_json(const MuscleState& s) {
  const Vec3 r = units::m_to_mm(1.0) * s.path.moment_arm_O;
  return {{"activation", s.activation},
          {"tension_g", units::N_to_gf(s.tension.tension)},
          {"tension_N", s.tension.tension},
          {"path_length_mm", units::m_to_mm(s.path.length)},
          {"l_norm", s.tension.norm_fiber_length},
          {"passive_force_norm", s.tension.passive_force},
          {"active_force_length", s.tension.active_force_length},
          {"moment_arm_mm", {r.x(), r.y(), r.z()}},
          {"wraps", s.path.wraps},
          {"arc_of_contact_deg", units::rad_to_deg(s.path.arc_of_contact)}};
}

nlohmann::json equilibrium_json(const OculomotorModel& model, Side side, const EquilibriumResult& r) {
  using units::rad_to_deg;
  nlohmann::json muscles = nlohmann::json::object();
  for (Muscle m : kAllMuscles) muscles[std::string(muscle_name(m))] = muscle_state_json(r.muscles[m]);
  return {{"eye", std::string(side_name(side))},
          {"model", model.name},
          {"status", std::string(status_name(r.status))},
          {"iterations", r.iterations},
          {"residual_Nm", r.residual},
          {"stable", r.stable},
          {"pose",
           {{"h", rad_to_deg(r.pose.h)},
            {"v", rad_to_deg(r.pose.v)},
            {"t", rad_to_deg(r.pose.t)},
            {"az", rad_to_deg(r.gaze.az)},
            {"el", rad_to_deg(r.gaze.el)}}},
          {"tissue", {{"angle_deg", rad_to_deg(r.tissue.angle)},
                      {"torque_Nm", r.tissue.torque_magnitude}}},
          {"muscles", muscles}};
}

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

}  // namespace eyesim::cli

namespace eyesim::cli {
std::array<double, 2> parse_gaze_option_deg(const Args& args) {
  const auto text = args.value("--gaze");
  if (!text) throw InputError("--gaze", "is required (AZ,EL in degrees, e.g. --gaze 15,-10)");
  const auto deg = parse_number_list(*text, 2, "--gaze");
  for (double g : deg)
    if (std::abs(g) > 60) throw InputError("--gaze", "angles must be within ±60 degrees");
  return {deg[0], deg[1]};
}

std::string read_text_file(const std::string& path, const std::string& option) {
  std::ifstream in(path);
  if (!in) throw InputError(option, "cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

InputError rename_input_error(const InputError& e, const std::map<std::string, std::string>& fields) {
  const std::string& w = e.where();
  const size_t slash = w.find('/');
  const auto it = fields.find(w.substr(0, slash));
  if (it == fields.end()) return e;
  return InputError(slash == std::string::npos ? it->second : it->second + ": " + w.substr(slash), e.reason());
}

reports::ImageFormat plot_format_for(const std::string& path, const std::string& option) {
  const auto dot = path.rfind('.');
  const auto f = dot == std::string::npos ? std::nullopt : reports::image_format_from_name(path.substr(dot + 1));
  if (!f) throw InputError(option, "file name must end in .svg, .png or .pdf: " + path);
  return *f;
}

}  // namespace eyesim::cli
