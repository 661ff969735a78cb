#pragma once
// Conversions shared by the subcommands: parsing activation lists, loading the --model, and the
// JSON/text forms of engine results in clinical units (mm, g, deg).
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.hpp"
#include "eyesim/clinical/serialize.hpp"
#include "eyesim/engine/detail/json_finite.hpp"
#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"
#include "eyesim/engine/statics.hpp"
#include "eyesim/reports/hess_chart.hpp"

namespace eyesim::cli {

/// Parses "LR=0.2,MR=0.2,SR=0.1,IR=0.1,SO=0.1,IO=0.1": every muscle exactly once, values in
/// [0, 1]. Throws InputError(option, ...) naming the muscle or token at fault.
MuscleActivations parse_activations(const std::string& text, const std::string& option);

/// "MUSCLE=VALUE,..." for all six muscles with values in [lo, hi] (activation lists use [0, 1]).
MuscleActivations parse_muscle_values(const std::string& text, const std::string& option, double lo, double hi);

/// Exactly `count` comma-separated finite numbers.
std::vector<double> parse_number_list(const std::string& text, size_t count, const std::string& option);
/// The required `--gaze AZ,EL` option: {az, el} in degrees as typed (each within ±60), head frame.
std::array<double, 2> parse_gaze_option_deg(const Args& args);

/// The model named by --model (built-in name or file), default model if absent.
OculomotorModel load_model_option(const Args& args);

/// Side from --eye (required if `required`, else default right).
Side parse_side_option(const Args& args, bool required);

/// JSON of one muscle's state in clinical units (the `muscles.<M>` object of `statics --json`).
nlohmann::json muscle_state_json(const MuscleState& s);
/// The whole `statics --json` document.
nlohmann::json equilibrium_json(const OculomotorModel& model, Side side, const EquilibriumResult& r);

/// Image format of a --plot FILE from its extension (.svg, .png, .pdf); throws InputError(option).
reports::ImageFormat plot_format_for(const std::string& path, const std::string& option);

using clinical::unsigned_zero;  // eyesim/clinical/serialize.hpp

/// The whole text of the file at `path`; InputError(option, "cannot open <path>") if unreadable.
std::string read_text_file(const std::string& path, const std::string& option);

/// `e` with its where() renamed from a request field to the command-line option that set it:
/// `fields` maps a field ("accuracy") to its option ("--accuracy"); a where() of the form
/// "<field>/<rest>" becomes "<option>: /<rest>". Unmapped errors come back unchanged.
InputError rename_input_error(const InputError& e, const std::map<std::string, std::string>& fields);
/// Calls `f` (a service request); an InputError it throws names the option (rename_input_error).
template <class F>
auto with_option_names(const std::map<std::string, std::string>& fields, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw rename_input_error(e, fields);
  }
}

/// Rounds to a fixed number of decimals for printing (JSON keeps full precision).
std::string fixed(double x, int decimals);

}  // namespace eyesim::cli

namespace eyesim::cli {
/// Nothing that is not finite may be printed as a result (engine/detail/json_finite.hpp).
using eyesim::detail::require_finite_json;
}  // namespace eyesim::cli
