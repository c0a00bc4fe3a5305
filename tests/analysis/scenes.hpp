#pragma once
// Small scenes and cameras for the analysis tests.
#include <cmath>
#include <string>

#include "core/frame_spec.hpp"
#include "core/toml_reader.hpp"
#include "scene/scene.hpp"

namespace aeoss::test {

inline std::string scene_text(const std::string& objects) {
  return R"(
[scene]
name = "analysis"
origin = { lat = 30.0, lon = -86.0, height = 0.0 }
[terrain]
size = { east = 4000.0, north = 4000.0 }
tones = { day_bright = 100, day_dark = 80, night_bright = 60, night_dark = 50 }
)" + objects;
}

inline Environment scene(const std::string& objects) {
  return compile_scene(read_toml_text(scene_text(objects), "analysis.toml"));
}

/// A camera at `position` looking north, level; fields of view in degrees.
inline FrameSpec looking_north(dvec3 position, int width = 320, int height = 240,
                               double fov_h = 20.0, double fov_v = 15.0) {
  FrameSpec s;
  s.camera.position = position;
  s.camera.axes = dmat3(dvec3(0, 1, 0), dvec3(1, 0, 0), dvec3(0, 0, 1));
  s.camera.tan_half_h = std::tan(fov_h / 2.0 * degrees);
  s.camera.tan_half_v = std::tan(fov_v / 2.0 * degrees);
  s.camera.width = width;
  s.camera.height = height;
  s.camera.near = 1.0;
  s.conditions.fog.half_distance = 1e9;
  s.conditions.fog.tone = 128;
  s.render.min_object_pixels = 0.0;
  return s;
}

}  // namespace aeoss::test
