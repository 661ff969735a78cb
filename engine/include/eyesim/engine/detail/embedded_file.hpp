#pragma once
// A file compiled into a library by cmake/embed_files.cmake (built-in models, example patients,
// scenes), and the name-or-path rule every loader of such files follows.
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "eyesim/engine/errors.hpp"

namespace eyesim::detail {

struct EmbeddedFile {
  std::string_view name;  ///< file stem, e.g. "openeyesim-2016"
  std::string_view text;  ///< whole file content
};

/// A loader's argument is a file path if it contains '/' or ends in ".json"; else a built-in name.
inline bool is_file_path(const std::string& name_or_path) {
  return name_or_path.find('/') != std::string::npos || (name_or_path.size() > 5 && name_or_path.ends_with(".json"));
}

/// The names of `files`, in order.
inline std::vector<std::string> embedded_names(const std::vector<EmbeddedFile>& files) {
  std::vector<std::string> names;
  for (const EmbeddedFile& f : files) names.emplace_back(f.name);
  return names;
}

/// The text of the built-in file `name`, or InputError(name, "no such <what> (built-in: a, b; or
/// give a path to a .json file)").
inline std::string embedded_text(const std::vector<EmbeddedFile>& files, const std::string& name, const std::string& what) {
  for (const EmbeddedFile& f : files)
    if (f.name == name) return std::string(f.text);
  std::string known;
  for (const EmbeddedFile& f : files) known += (known.empty() ? "" : ", ") + std::string(f.name);
  throw InputError(name, "no such " + what + " (built-in: " + known + "; or give a path to a .json file)");
}

/// The whole text of the file at `path`, or InputError(path, "cannot open <what> file").
inline std::string read_file_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open " + what + " file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace eyesim::detail
