#pragma once
// Example patients (patients/*.json) compiled into the library by cmake/embed_files.cmake.
#include <vector>

#include "eyesim/engine/detail/embedded_file.hpp"

namespace eyesim::detail {
const std::vector<EmbeddedFile>& embedded_patient_files();
}  // namespace eyesim::detail
