#pragma once
// Small scenes, flight paths and cameras for the analysis tests.
#include <cmath>
#include <initializer_list>
#include <sstream>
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

/// A TOML basic string of `s` (quotes and backslashes escaped).
inline std::string toml_string(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) q += c == '"' || c == '\\' ? std::string{'\\', c} : std::string(1, c);
  return q + "\"";
}

/// One `box_building` object table.
inline std::string box_text(const std::string& name, double east, double north, double length,
                            double width, double height) {
  std::ostringstream t;
  t << std::showpoint << "\n[[object]]\nmodel = \"box_building\"\nname = " << toml_string(name)
    << "\nat = { east = " << east << ", north = " << north << " }\nsize = { length = " << length
    << ", width = " << width << ", height = " << height << " }\n";
  return t.str();
}

struct PathPoint {
  double time, lat, lon, height;
};

/// A flight path over `scene.toml` (beside it) at 10 frames a second: the visual sensor
/// looking at the object named `look_at`, in daylight with light fog, through the
/// waypoints given.
inline std::string path_text(const std::string& look_at, double duration, int width, int height,
                             double fov_h, double fov_v, std::initializer_list<PathPoint> points) {
  std::ostringstream t;
  t.precision(17);
  t << std::showpoint;  // TOML floats, not integers
  t << "[sequence]\nscene = \"scene.toml\"\nfps = 10\nduration = " << duration
    << "\n[camera]\nresolution = [" << width << ", " << height
    << "]\nfov = { horizontal = " << fov_h << ", vertical = " << fov_v
    << " }\nlook_at = { object = " << toml_string(look_at) << " }\n[sensor]\npreset = \"visual\"\n";
  for (const PathPoint& p : points)
    t << "[[waypoint]]\ntime = " << p.time << "\nlat = " << p.lat << "\nlon = " << p.lon
      << "\nheight = " << p.height << "\n";
  t << "[[condition]]\ntime = 0.0\nday_night = 1.0\nfog = { tone = 150, half_distance = 5000.0 }\n";
  return t.str();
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
