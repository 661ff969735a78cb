#pragma once
/// Loading model files (schema "eyesim.model/1", docs/model.md §Model file). The file describes
/// the right eye in the seed's Table 1 frame and clinical units (mm, g, deg, ms); the loader
/// validates every field, converts to SI once, builds the muscle curves and makes the left eye as
/// the mirror image of the right.
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/errors.hpp"
#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// Parses model JSON text. `source` names where it came from (for messages and `model.source`).
/// Throws InputError whose where() is the JSON path of the first bad field, e.g.
/// "muscles.SO.optimal_fiber_length_mm" with reason "must be > 0".
OculomotorModel parse_model_json(std::string_view text, const std::string& source);

/// Reads and parses a model file. Throws InputError (where() = the path) if it cannot be read.
OculomotorModel load_model_file(const std::string& path);

/// Names of the models compiled into eyesim (from engine/models/*.json).
std::vector<std::string> builtin_model_names();

/// The built-in model of that name. Throws InputError("--model", ...) listing the known names.
OculomotorModel load_builtin_model(const std::string& name);

/// The name of the default model ("openeyesim-2016").
const char* default_model_name();

// load_model(name_or_path), which also reads .osim files, is in load_model.hpp (eyesim_interop).

}  // namespace eyesim
