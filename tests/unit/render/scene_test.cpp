// Scene files (docs/render.md §Scene files): the shipped scenes load, bad files name the JSON
// pointer of the offending value, as patient files do.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "eyesim/engine/errors.hpp"
#include "eyesim/render/scene.hpp"

namespace eyesim::render {
namespace {

const std::string kMinimal = R"({"schema": "eyesim.scene/1", "name": "t", "objects": [
  {"type": "sphere", "center": [0, 1, 0], "radius": 0.1},
  {"type": "plane", "center": [0, 2, 0], "normal": [0, -1, 0], "up": [0, 0, 1], "size": [1, 1],
   "checker": {"cells": [4, 2], "color": [0, 0, 0]}}]})";

// Every built-in scene parses; the three the issue asks for are there with their fixation target.
TEST(Scene, BuiltInScenesLoad) {
  const auto names = builtin_scene_names();
  for (const char* want : {"room", "hess-screen", "checkerboard-wall"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  for (const auto& n : names) {
    SCOPED_TRACE(n);
    const Scene s = load_scene(n);
    EXPECT_EQ(s.name, n);
    EXPECT_TRUE(s.fixation_target);
    EXPECT_FALSE(s.objects.empty());
  }
  // The Hess screen is 50 cm away and carries the 16 target dots of the inner and outer fields,
  // the 30° right one where the line of sight at az = 30° meets the screen.
  const Scene hess = load_scene("hess-screen");
  int dots = 0;
  bool found_30_right = false;
  for (const auto& o : hess.objects)
    if (o.type == ShapeType::Sphere) {
      ++dots;
      if (std::abs(o.sphere.center.x() - 0.5 * std::tan(30 * M_PI / 180)) < 1e-3 && std::abs(o.sphere.center.z()) < 1e-9)
        found_30_right = true;
    }
  EXPECT_EQ(dots, 16);
  EXPECT_TRUE(found_30_right);
  // The checkerboard wall is 1 m ahead.
  EXPECT_NEAR(load_scene("checkerboard-wall").objects.at(0).plane.center.y(), 1.0, 1e-12);
}

TEST(Scene, MinimalSceneParses) {
  const Scene s = parse_scene_json(kMinimal);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].type, ShapeType::Sphere);
  EXPECT_DOUBLE_EQ(s.objects[0].sphere.radius, 0.1);
  ASSERT_TRUE(s.objects[1].checker);
  EXPECT_EQ(s.objects[1].checker->cells[0], 4);
  EXPECT_FALSE(s.fixation_target);
}

std::string where_of(const std::string& text) {
  try {
    parse_scene_json(text);
  } catch (const InputError& e) {
    return e.where();
  }
  return "(accepted)";
}

std::string edit(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// A bad scene file is refused with the JSON pointer of the offending value (exit 2 in the CLI).
TEST(Scene, BadScenesNameTheJsonPointer) {
  EXPECT_EQ(where_of("{not json"), "/");
  EXPECT_EQ(where_of(edit("eyesim.scene/1", "eyesim.scene/2")), "/schema");
  EXPECT_EQ(where_of(edit("\"radius\": 0.1", "\"radius\": -0.1")), "/objects/0/radius");
  EXPECT_EQ(where_of(edit("\"radius\": 0.1", "\"radius\": \"big\"")), "/objects/0/radius");
  EXPECT_EQ(where_of(edit("\"radius\": 0.1", "\"radius\": 0.1, \"radiuss\": 1")), "/objects/0/radiuss");
  EXPECT_EQ(where_of(edit("\"type\": \"sphere\"", "\"type\": \"cone\"")), "/objects/0/type");
  EXPECT_EQ(where_of(edit("\"center\": [0, 1, 0]", "\"center\": [0, 1]")), "/objects/0/center");
  EXPECT_EQ(where_of(edit("\"center\": [0, 1, 0]", "\"center\": [0, 1000001, 0]")), "/objects/0/center");
  EXPECT_EQ(where_of(edit("\"normal\": [0, -1, 0]", "\"normal\": [0, 0, 0]")), "/objects/1/normal");
  EXPECT_EQ(where_of(edit("\"up\": [0, 0, 1]", "\"up\": [0, 2, 0]")), "/objects/1/up");
  EXPECT_EQ(where_of(edit("\"size\": [1, 1]", "\"size\": [1, 0]")), "/objects/1/size/1");
  EXPECT_EQ(where_of(edit("\"cells\": [4, 2]", "\"cells\": [4, 2.5]")), "/objects/1/checker/cells/1");
  EXPECT_EQ(where_of(edit("\"color\": [0, 0, 0]", "\"color\": [0, 0, 1.5]")), "/objects/1/checker/color/2");
  EXPECT_EQ(where_of(edit("\"name\": \"t\",", "")), "/name");
  EXPECT_EQ(where_of(edit("\"name\": \"t\",", "\"name\": \"t\", \"light\": {\"direction\": [0, 0, 0]},")), "/light/direction");
  EXPECT_EQ(where_of(edit("\"name\": \"t\",", "\"name\": \"t\", \"fixation_target\": {\"position\": [0, 1, 0], \"radius\": 0},")),
            "/fixation_target/radius");
  EXPECT_EQ(where_of(edit("\"name\": \"t\",", "\"name\": \"t\", \"background\": [1, 1, -1],")), "/background/2");
}

// A texture that is missing or not a PNG is an error at the texture's JSON pointer.
TEST(Scene, BadTextureNamesTheJsonPointer) {
  const std::string bad_png = ::testing::TempDir() + "eyesim_not_a_png.png";
  std::ofstream(bad_png) << "not a png";
  for (const std::string& file : {std::string("/nonexistent/dir/wood.png"), bad_png}) {
    SCOPED_TRACE(file);
    const std::string text = edit("\"size\": [1, 1],", "\"size\": [1, 1], \"texture\": {\"file\": \"" + file + "\"},");
    EXPECT_EQ(where_of(text), "/objects/1/texture/file");
  }
  EXPECT_EQ(where_of(edit("\"size\": [1, 1],", "\"size\": [1, 1], \"texture\": {\"file\": \"" + bad_png + "\", \"repeat\": [1, 0]},")),
            "/objects/1/texture/repeat/1");
}

TEST(Scene, LoadSceneNamesTheArgumentAndTheFile) {
  try {
    load_scene("no-such-scene");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "no-such-scene");
    EXPECT_NE(std::string(e.what()).find("room"), std::string::npos);
  }
  const std::string path = ::testing::TempDir() + "bad_scene.json";
  std::ofstream(path) << edit("\"radius\": 0.1", "\"radius\": 0");
  try {
    load_scene(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path + ":/objects/0/radius");
  }
  EXPECT_THROW(load_scene("/nonexistent/dir/scene.json"), InputError);
}

}  // namespace
}  // namespace eyesim::render
