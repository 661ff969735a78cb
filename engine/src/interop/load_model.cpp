#include "eyesim/engine/load_model.hpp"

#include "eyesim/engine/model_io.hpp"
#include "eyesim/engine/osim_import.hpp"

namespace eyesim {

OculomotorModel load_model(const std::string& name_or_path) {
  if (name_or_path.empty()) return load_builtin_model(default_model_name());
  const bool is_osim = name_or_path.size() > 5 && name_or_path.ends_with(".osim");
  if (is_osim) return load_osim_model(name_or_path);
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.ends_with(".json"));
  return is_path ? load_model_file(name_or_path) : load_builtin_model(name_or_path);
}

}  // namespace eyesim
