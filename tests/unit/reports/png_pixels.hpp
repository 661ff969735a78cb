#pragma once
// Test helper: decode a PNG held in memory with cairo and read pixels (no golden images: tests
// sample the colour where the numbers say something must be drawn).
#include <cairo.h>

#include <cstring>
#include <string>

namespace eyesim::reports::testing {

struct Rgb {
  int r, g, b;
};

/// Owns the decoded image; status() is CAIRO_STATUS_SUCCESS when the bytes were a valid PNG.
class PngImage {
 public:
  explicit PngImage(const std::string& png) : data_(png) {
    surface_ = cairo_image_surface_create_from_png_stream(read, this);
    cairo_surface_flush(surface_);
  }
  ~PngImage() { cairo_surface_destroy(surface_); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  cairo_status_t status() const { return cairo_surface_status(surface_); }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  cairo_surface_t* surface() const { return surface_; }
  /// Pixel at (x, y) in PNG pixels; ARGB32 is stored B G R A on little-endian machines.
  Rgb at(double x, double y) const {
    const unsigned char* p = cairo_image_surface_get_data(surface_) +
                             static_cast<int>(y) * cairo_image_surface_get_stride(surface_) + 4 * static_cast<int>(x);
    return {p[2], p[1], p[0]};
  }

 private:
  static cairo_status_t read(void* closure, unsigned char* out, unsigned int length) {
    auto* self = static_cast<PngImage*>(closure);
    if (self->pos_ + length > self->data_.size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(out, self->data_.data() + self->pos_, length);
    self->pos_ += length;
    return CAIRO_STATUS_SUCCESS;
  }
  const std::string& data_;
  size_t pos_ = 0;
  cairo_surface_t* surface_;
};

}  // namespace eyesim::reports::testing
