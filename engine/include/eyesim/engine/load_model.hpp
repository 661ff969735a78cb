#pragma once
/// The model dispatcher of the command line and the patient files: one string names a built-in
/// model, an eyesim JSON model file or an OpenSim .osim file. It lives in the interop library
/// (eyesim_interop, engine/src/interop/load_model.cpp) because it reads .osim files; the engine's
/// core only reads JSON (model_io.hpp).
#include <string>

#include "eyesim/engine/eye_model.hpp"

namespace eyesim {

/// `name_or_path` is a built-in model name, or a path to a model file (anything containing '/'
/// or ending in ".json" or ".osim"). A path ending in ".osim" is an OpenSim model, read by
/// load_osim_model() (osim_import.hpp, docs/interop.md); any other path is eyesim JSON
/// (load_model_file(), model_io.hpp). Empty means the default model (default_model_name()).
/// Returns the model with both eyes in SI (eye_model.hpp). Throws InputError: where() = "--model"
/// for an unknown built-in name (the message lists the known ones), the path when a file cannot be
/// read, or the JSON path / XML element of the first bad field.
OculomotorModel load_model(const std::string& name_or_path);

}  // namespace eyesim
