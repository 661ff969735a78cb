#pragma once
/// PNG encoding of rendered images with libpng at its fastest setting (zlib level 1, no row
/// filter): at the default level the encoding costs more than the rendering (docs/render.md §PNG).
#include <string>

#include "eyesim/render/eye_views.hpp"

namespace eyesim::render {

/// The PNG file bytes (8-bit RGB, non-interlaced) of `image`. Throws std::invalid_argument if
/// the image's size and rgb buffer disagree, std::runtime_error if libpng fails.
std::string encode_png(const Image& image);

/// Writes encode_png(image) to `path` atomically (write_file_atomically); throws WriteError.
void write_png_file(const std::string& path, const Image& image);

}  // namespace eyesim::render
