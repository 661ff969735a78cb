#pragma once
// Triangle soup of a scene in H (render/src only): per vertex position [m], unit normal, linear
// RGB colour and an unlit flag, kFloatsPerVertex floats, counter-clockwise seen from outside.
#include <vector>

#include "eyesim/render/scene.hpp"

namespace eyesim::render::detail {

inline constexpr int kFloatsPerVertex = 10;

struct Mesh {
  std::vector<float> vertices;
  int vertex_count() const { return static_cast<int>(vertices.size() / kFloatsPerVertex); }
};

/// Replaces `out`'s contents with the triangles of every object and the fixation target (its
/// capacity is kept, so a reused Mesh does not allocate once warm).
void build_scene_mesh(const Scene& scene, Mesh& out);

}  // namespace eyesim::render::detail
