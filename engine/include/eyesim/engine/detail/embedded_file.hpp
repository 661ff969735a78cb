#pragma once
// A file compiled into a library by cmake/embed_files.cmake (built-in models, example patients).
#include <string_view>

namespace eyesim::detail {

struct EmbeddedFile {
  std::string_view name;  ///< file stem, e.g. "openeyesim-2016"
  std::string_view text;  ///< whole file content
};

}  // namespace eyesim::detail
