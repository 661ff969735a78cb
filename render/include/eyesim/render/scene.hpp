#pragma once
/// Scenes for the eye cameras (docs/render.md §Scene files): plain data read from a
/// "eyesim.scene/1" JSON file. Every position is in the head frame H (DESIGN.md §2: origin midway
/// between the globe centres, x = patient's right, y = forward, z = up) in metres; colours are
/// linear RGB in [0, 1]. A Scene holds no GL state: it can be shared by any number of threads.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eyesim/engine/frames.hpp"

namespace eyesim::render {

using Color = std::array<double, 3>;  ///< linear RGB, each in [0, 1]

/// An alternating second colour over a grid of cells (a checkerboard); cells[0] along the
/// object's first in-plane axis, cells[1] along the second.
struct Checker {
  std::array<int, 2> cells{8, 8};
  Color color{0, 0, 0};
};

/// A rectangle centred at `center` [m, H] with unit `normal`; `up` (projected into the plane)
/// gives its second axis, right = up × normal its first. size = (width along right, height along up) [m].
struct Plane {
  Vec3 center{0, 0, 0}, normal{0, -1, 0}, up{0, 0, 1};
  std::array<double, 2> size{1, 1};
};
/// An axis-aligned box (axes of H) centred at `center` with edge lengths `size` [m].
struct Box {
  Vec3 center{0, 0, 0}, size{0.1, 0.1, 0.1};
};
/// A sphere [m, H].
struct Sphere {
  Vec3 center{0, 0, 0};
  double radius = 0.05;
};
/// A closed cylinder from the centre of its base disc `base` to that of its top disc `top` [m, H].
struct Cylinder {
  Vec3 base{0, 0, 0}, top{0, 0, 0.1};
  double radius = 0.05;
};

/// An image decoded from a PNG file for a textured plane: 8-bit RGB, rows top first.
struct Texture {
  std::string file;  ///< the path it was read from
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

enum class ShapeType { Plane, Box, Sphere, Cylinder };

/// One object of the scene: its shape (the member named by `type` is the one used), its colour,
/// an optional checkerboard and texture (planes only: the texture's top row along the plane's top
/// edge, repeated texture_repeat times across width and height, multiplied by `color`) and
/// whether it is lit (unlit objects keep their exact colour in the image, which the fixation
/// target relies on).
struct SceneObject {
  ShapeType type = ShapeType::Box;
  Plane plane;
  Box box;
  Sphere sphere;
  Cylinder cylinder;
  Color color{0.8, 0.8, 0.8};
  std::optional<Checker> checker;
  std::shared_ptr<const Texture> texture;  ///< null: no texture
  std::array<double, 2> texture_repeat{1, 1};
  bool unlit = false;
};

/// One directional light: `direction` is the unit direction the light travels in H (a light from
/// above-behind the head shining forward-down has direction ≈ (0, 0.5, -0.87)); `ambient` is the
/// fraction of each object's colour seen without direct light.
struct DirectionalLight {
  Vec3 direction{0, 0.5, -0.866};
  Color color{1, 1, 1};
  double ambient = 0.35;
};

/// The fixation target: an unlit sphere of one distinct colour (its pixels are found by colour).
struct FixationTarget {
  Vec3 position{0, 0.5, 0};
  double radius = 0.004;
  Color color{1, 0, 1};
};

struct Scene {
  std::string name;         ///< from the file ("room")
  std::string description;  ///< one line, from the file
  Color background{0.6, 0.7, 0.8};
  DirectionalLight light;
  std::optional<FixationTarget> fixation_target;
  std::vector<SceneObject> objects;
};

/// Parses a scene file's text (schema "eyesim.scene/1", docs/render.md). Texture files are read
/// (PNG) relative to `base_dir` unless absolute (empty: the working directory). Throws InputError
/// whose where() is the JSON pointer of the offending value ("/objects/2/radius") for invalid
/// JSON, an unknown or missing field, a wrong type, a non-finite or out-of-range number, a zero
/// vector, or a texture file that cannot be read as a PNG of at most 4096×4096 pixels.
Scene parse_scene_json(const std::string& text, const std::string& base_dir = "");

/// A built-in scene by name ("room", "hess-screen", "checkerboard-wall"; compiled into the
/// library from data/scenes/), or a scene file when the argument contains '/' or ends in .json.
/// Throws InputError naming the argument for an unknown name or an unreadable file, and
/// "<path>:<JSON pointer>" for a bad file.
Scene load_scene(const std::string& name_or_path);

/// The names of the built-in scenes, in file-name order.
std::vector<std::string> builtin_scene_names();

}  // namespace eyesim::render
