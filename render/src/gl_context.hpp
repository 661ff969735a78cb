#pragma once
// The renderer's OSMesa contexts (render/src only; includes no GL header so the callers stay
// GL-free): a process-wide pool, each context leased by one thread for one frame, created when no
// free one is left, kept for every later frame (docs/render.md §Driver, contexts, threads).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "eyesim/render/eye_views.hpp"
#include "mesh.hpp"

namespace eyesim::render::detail {

class GlContext {
 public:
  /// Creates the context: core profile first, then legacy; only legacy if `legacy_only`. Throws
  /// std::runtime_error if OSMesa can create neither.
  explicit GlContext(bool legacy_only);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes the context current on a width×height RGBA framebuffer (reallocated only when the
  /// size changes); compiles the shaders on first use.
  void make_current(int width, int height);
  /// Unbinds the context from the calling thread (if current there), so another may bind it.
  void release_current();
  Mesh& scratch_mesh() { return mesh_; }
  void upload(const Mesh& mesh);
  /// Clears to the scene's background and draws the uploaded mesh with clip-from-H matrix mvp,
  /// seen from `eye` [m, H] (faces are lit on the side facing it).
  void draw(const Scene& scene, const Eigen::Matrix4f& mvp, const Vec3& eye, const Mesh& mesh);
  /// The framebuffer as a top-row-first RGB image (OSMesa's buffer is bottom-up).
  /// With depth = true also Image::depth, linearised with the clip distances near and far [m].
  Image read_image(bool depth = false, double near = 0, double far = 0) const;
  /// The framebuffer's colour as PNG bytes (encode_png's format), encoded straight from its
  /// bottom-up RGBA rows: the same file as encode_png(read_image()) without the RGB copy.
  std::string encode_png() const;
  const DriverInfo& info() const { return info_; }
  bool legacy_only() const { return legacy_only_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::uint8_t> buffer_;  // RGBA, bottom row first
  int width_ = 0, height_ = 0;
  Mesh mesh_;
  DriverInfo info_;
  bool legacy_only_;
};

/// A context of the pool, held by the calling thread while the lease lives: a free one of the kind
/// EYESIM_GL_CONTEXT asks for now (the one this thread used last when it is free) or, when none is
/// free, a new one. The context may have
/// been current on another thread before: make_current binds it to this one. The destructor
/// releases it from this thread and returns it to the pool. Throws what GlContext() throws.
class GlContextLease {
 public:
  GlContextLease();
  ~GlContextLease();
  GlContextLease(const GlContextLease&) = delete;
  GlContextLease& operator=(const GlContextLease&) = delete;
  GlContext& operator*() const { return *context_; }
  GlContext* operator->() const { return context_; }

 private:
  GlContext* context_;
};


}  // namespace eyesim::render::detail
