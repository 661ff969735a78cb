// JSON inputs of the requests: Hess targets and gaze keyframes (a CLI file or an HTTP body).
#include <nlohmann/json.hpp>
#include <set>

#include "eyesim/clinical/serialize.hpp"
#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/units.hpp"

namespace eyesim::clinical {
namespace {

using nlohmann::json;

json parse_array(const std::string& text, const std::string& source, const char* shape) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array() || j.empty())
    throw InputError(source, std::string("must hold a non-empty JSON array of ") + shape);
  return j;
}

// Every key of `x` must be in `known`, and `required` ones must be numbers.
void check_keys(const json& x, const std::string& where, const std::set<std::string>& known,
                const std::vector<std::string>& numbers, const char* shape) {
  if (!x.is_object()) throw InputError(where, std::string("must be ") + shape);
  for (const auto& n : numbers)
    if (!x.contains(n) || !x[n].is_number()) throw InputError(where, std::string("must be ") + shape);
  for (auto it = x.begin(); it != x.end(); ++it)
    if (!known.count(it.key())) throw InputError(where + "/" + it.key(), "unknown key");
}

}  // namespace

std::vector<HessTarget> parse_hess_targets_json(const std::string& text, const std::string& source) {
  const char* shape = "{\"az\": deg, \"el\": deg}";
  const json j = parse_array(text, source, shape);
  std::vector<HessTarget> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const json& x = j[i];
    const std::string where = source + ": /" + std::to_string(i);
    check_keys(x, where, {"az", "el", "field"}, {"az", "el"}, shape);
    if (x.contains("field") && !x["field"].is_string()) throw InputError(where + "/field", "must be a string");
    HessTarget t{x.value("field", std::string("custom")),
                 {units::deg_to_rad(x["az"].get<double>()), units::deg_to_rad(x["el"].get<double>())}};
    check_hess_target(t, where);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<GazeKeyframe> parse_gaze_keyframes_json(const std::string& text, const std::string& source) {
  const char* shape = "{\"t\": s, \"az\": deg, \"el\": deg}";
  const json j = parse_array(text, source, "{\"t\", \"az\", \"el\"}");
  std::vector<GazeKeyframe> keys;
  for (size_t i = 0; i < j.size(); ++i) {
    const json& x = j[i];
    const std::string where = source + ": /" + std::to_string(i);
    check_keys(x, where, {"t", "az", "el", "ramp"}, {"t", "az", "el"}, shape);
    if (x.contains("ramp") && !x["ramp"].is_boolean()) throw InputError(where + "/ramp", "must be true or false");
    GazeKeyframe k{x["t"].get<double>(),
                   {units::deg_to_rad(x["az"].get<double>()), units::deg_to_rad(x["el"].get<double>())},
                   x.value("ramp", false)};
    check_simulation_gaze(k.gaze, where);
    keys.push_back(k);
  }
  return keys;
}

}  // namespace eyesim::clinical
