#include "eyesim/render/scene.hpp"

#include <png.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "embedded_scenes.hpp"
#include "eyesim/engine/detail/json_reader.hpp"

namespace eyesim::render {
namespace {

using detail::JsonObject;
using detail::PathStyle;
using nlohmann::json;

constexpr double kMaxExtent = 1000;  // m; anything farther is a typo (millimetres for metres)
constexpr int kMaxCells = 512;

Color read_color(const JsonObject& o, const std::string& key) {
  const Vec3 c = o.vec3(key);
  for (int i = 0; i < 3; ++i)
    if (!(c[i] >= 0 && c[i] <= 1))
      throw InputError(o.child_path(key) + "/" + std::to_string(i), "colour components must be in [0, 1], got " + JsonObject::fmt(c[i]));
  return {c[0], c[1], c[2]};
}

Vec3 read_point(const JsonObject& o, const std::string& key) {
  const Vec3 p = o.vec3(key);
  if (p.cwiseAbs().maxCoeff() > kMaxExtent)
    throw InputError(o.child_path(key), "must lie within " + JsonObject::fmt(kMaxExtent) + " m of the head (positions are in metres)");
  return p;
}

Vec3 read_direction(const JsonObject& o, const std::string& key) {
  const Vec3 d = o.vec3(key);
  if (!(d.norm() > 1e-9)) throw InputError(o.child_path(key), "must be a non-zero vector");
  return d.normalized();
}

double read_length(const JsonObject& o, const std::string& key) {
  const double x = o.positive(key);
  if (x > kMaxExtent) throw InputError(o.child_path(key), "must be <= " + JsonObject::fmt(kMaxExtent) + " m, got " + JsonObject::fmt(x));
  return x;
}

constexpr int kMaxTextureSize = 4096;

// Decodes a PNG file to 8-bit RGB, rows top first (libpng's simplified API).
std::shared_ptr<const Texture> read_texture(const std::string& path, const std::string& where) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw InputError(where, "cannot read PNG file \"" + path + "\": " + img.message);
  if (img.width < 1 || img.height < 1 || img.width > kMaxTextureSize || img.height > kMaxTextureSize) {
    png_image_free(&img);
    throw InputError(where, "texture \"" + path + "\" must be at most 4096x4096 pixels");
  }
  img.format = PNG_FORMAT_RGB;
  auto t = std::make_shared<Texture>();
  t->file = path;
  t->width = static_cast<int>(img.width);
  t->height = static_cast<int>(img.height);
  t->rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, t->rgb.data(), 0, nullptr))
    throw InputError(where, "cannot decode PNG file \"" + path + "\": " + img.message);
  return t;
}

SceneObject read_object(const JsonObject& o, const std::string& base_dir) {
  SceneObject obj;
  const std::string type = o.string("type");
  std::set<std::string> allowed{"type", "name", "color", "unlit"};
  if (type == "plane") {
    obj.type = ShapeType::Plane;
    allowed.insert({"center", "normal", "up", "size", "checker", "texture"});
    o.allow_only(allowed);
    obj.plane.center = read_point(o, "center");
    obj.plane.normal = read_direction(o, "normal");
    obj.plane.up = read_direction(o, "up");
    if (obj.plane.up.cross(obj.plane.normal).norm() < 1e-6) throw InputError(o.child_path("up"), "must not be parallel to normal");
    const auto& s = o.at("size");
    if (!s.is_array() || s.size() != 2) throw InputError(o.child_path("size"), "must be an array of 2 numbers [width, height] in m");
    const json size_json{{"0", s[0]}, {"1", s[1]}};
    const JsonObject size_obj(size_json, o.child_path("size"), PathStyle::Pointer);
    obj.plane.size = {read_length(size_obj, "0"), read_length(size_obj, "1")};
    if (o.has("checker")) {
      const JsonObject c = o.object("checker");
      c.allow_only({"cells", "color"});
      const auto& cells = c.at("cells");
      if (!cells.is_array() || cells.size() != 2) throw InputError(c.child_path("cells"), "must be an array of 2 integers");
      Checker ch;
      for (size_t i = 0; i < 2; ++i) {
        const std::string where = c.child_path("cells") + "/" + std::to_string(i);
        if (!cells[i].is_number_integer() || cells[i].get<long long>() < 1 || cells[i].get<long long>() > kMaxCells)
          throw InputError(where, "must be an integer in [1, " + std::to_string(kMaxCells) + "]");
        ch.cells[i] = static_cast<int>(cells[i].get<long long>());
      }
      ch.color = read_color(c, "color");
      obj.checker = ch;
    }
    if (o.has("texture")) {
      const JsonObject t = o.object("texture");
      t.allow_only({"file", "repeat"});
      const std::string file = t.string("file");
      if (file.empty()) throw InputError(t.child_path("file"), "must name a PNG file");
      const std::filesystem::path p(file);
      const std::string path = p.is_absolute() || base_dir.empty() ? file : (std::filesystem::path(base_dir) / p).string();
      if (t.has("repeat")) {
        const auto& r = t.at("repeat");
        if (!r.is_array() || r.size() != 2) throw InputError(t.child_path("repeat"), "must be an array of 2 numbers");
        const json rj{{"0", r[0]}, {"1", r[1]}};
        const JsonObject ro(rj, t.child_path("repeat"), PathStyle::Pointer);
        obj.texture_repeat = {ro.in_range("0", 1e-3, 1e4), ro.in_range("1", 1e-3, 1e4)};
      }
      obj.texture = read_texture(path, t.child_path("file"));
    }
  } else if (type == "box") {
    obj.type = ShapeType::Box;
    allowed.insert({"center", "size"});
    o.allow_only(allowed);
    obj.box.center = read_point(o, "center");
    obj.box.size = o.vec3("size");
    for (int i = 0; i < 3; ++i)
      if (!(obj.box.size[i] > 0 && obj.box.size[i] <= kMaxExtent))
        throw InputError(o.child_path("size") + "/" + std::to_string(i), "must be in (0, 1000] m");
  } else if (type == "sphere") {
    obj.type = ShapeType::Sphere;
    allowed.insert({"center", "radius"});
    o.allow_only(allowed);
    obj.sphere.center = read_point(o, "center");
    obj.sphere.radius = read_length(o, "radius");
  } else if (type == "cylinder") {
    obj.type = ShapeType::Cylinder;
    allowed.insert({"base", "top", "radius"});
    o.allow_only(allowed);
    obj.cylinder.base = read_point(o, "base");
    obj.cylinder.top = read_point(o, "top");
    obj.cylinder.radius = read_length(o, "radius");
    if (!((obj.cylinder.top - obj.cylinder.base).norm() > 1e-9)) throw InputError(o.child_path("top"), "must differ from base");
  } else {
    throw InputError(o.child_path("type"), "unknown object type \"" + type + "\" (plane, box, sphere, cylinder)");
  }
  if (o.has("name")) (void)o.string("name");
  if (o.has("color")) obj.color = read_color(o, "color");
  obj.unlit = o.boolean_or("unlit", false);
  return obj;
}

}  // namespace

Scene parse_scene_json(const std::string& text, const std::string& base_dir) {
  const json doc = detail::parse_json_or_throw(text, "/");
  const JsonObject top(doc, "", PathStyle::Pointer);
  top.allow_only({"schema", "name", "description", "background", "light", "fixation_target", "objects"});
  const std::string schema = top.string("schema");
  if (schema != "eyesim.scene/1") throw InputError("/schema", "must be \"eyesim.scene/1\", got \"" + schema + "\"");
  Scene s;
  s.name = top.string("name");
  s.description = top.string_or("description", "");
  if (top.has("background")) s.background = read_color(top, "background");
  if (top.has("light")) {
    const JsonObject l = top.object("light");
    l.allow_only({"direction", "color", "ambient"});
    s.light.direction = read_direction(l, "direction");
    if (l.has("color")) s.light.color = read_color(l, "color");
    if (l.has("ambient")) s.light.ambient = l.in_range("ambient", 0, 1);
  }
  if (top.has("fixation_target")) {
    const JsonObject f = top.object("fixation_target");
    f.allow_only({"position", "radius", "color"});
    FixationTarget t;
    t.position = read_point(f, "position");
    if (f.has("radius")) t.radius = read_length(f, "radius");
    if (f.has("color")) t.color = read_color(f, "color");
    s.fixation_target = t;
  }
  const auto& objects = top.at("objects");
  if (!objects.is_array()) throw InputError("/objects", "must be an array of objects");
  for (size_t i = 0; i < objects.size(); ++i)
    s.objects.push_back(read_object(JsonObject(objects[i], "/objects/" + std::to_string(i), PathStyle::Pointer), base_dir));
  return s;
}

std::vector<std::string> builtin_scene_names() { return detail::embedded_names(detail::embedded_scene_files()); }

Scene load_scene(const std::string& name_or_path) {
  if (!detail::is_file_path(name_or_path))
    return parse_scene_json(detail::embedded_text(detail::embedded_scene_files(), name_or_path, "built-in scene"));
  const std::string text = detail::read_file_text(name_or_path, "scene");
  try {
    return parse_scene_json(text, std::filesystem::path(name_or_path).parent_path().string());
  } catch (const InputError& e) {
    throw InputError(name_or_path + ":" + e.where(), e.reason());
  }
}

}  // namespace eyesim::render
