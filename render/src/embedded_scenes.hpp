#pragma once
// The built-in scenes (data/scenes/*.json), compiled in by cmake/embed_files.cmake.
#include <vector>

#include "eyesim/engine/detail/embedded_file.hpp"

namespace eyesim::detail {
const std::vector<EmbeddedFile>& embedded_scene_files();
}  // namespace eyesim::detail
