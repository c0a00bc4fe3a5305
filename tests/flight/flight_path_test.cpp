#include "flight/flight_path.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <catch2/catch.hpp>
#include <fstream>

#include "../test_util.hpp"
#include "flight_test_util.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

const std::filesystem::path tiny = test::source_dir() / "tests/cases/tiny";

/// Writes the tiny fly-in with one substitution into a scratch file beside a copy of
/// its scene, and returns the error reading it gives ("" if none).
std::string error_with(const std::string& from, const std::string& to) {
  const auto dir = test::scratch_dir("flight-errors");
  std::filesystem::copy_file(tiny / "scene.toml", dir / "scene.toml");
  std::ifstream in(tiny / "fly-in.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(dir / "f.toml") << text;
  try {
    const FlightPath path = read_flight_path(dir / "f.toml");
    const Environment env = compile_scene(path.scene);
    frame_specs(path, env);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.substr(what.find("f.toml"));
  }
  return "";
}

}  // namespace

TEST_CASE("waypoint positions match GeographicLib's ENU about the scene origin", "[flight]") {
  const FlightPath path = read_flight_path(tiny / "fly-in.toml");
  const Environment env = compile_scene(path.scene);
  REQUIRE(path.frame_count == 6);
  const FrameSpec first = frame_spec(path, env, 1);
  // Independent route: geodetic -> ECEF -> rotate into the origin's ENU by hand.
  const auto& earth = GeographicLib::Geocentric::WGS84();
  double X, Y, Z, X0, Y0, Z0;
  earth.Forward(30.4660, -86.5300, 300.0, X, Y, Z);
  earth.Forward(env.origin.lat, env.origin.lon, env.origin.height, X0, Y0, Z0);
  const double la = env.origin.lat * degrees, lo = env.origin.lon * degrees;
  const dvec3 d(X - X0, Y - Y0, Z - Z0);
  const dvec3 east(-std::sin(lo), std::cos(lo), 0);
  const dvec3 north(-std::sin(la) * std::cos(lo), -std::sin(la) * std::sin(lo), std::cos(la));
  const dvec3 up(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
  CHECK(first.camera.position.x == Approx(glm::dot(d, east)).margin(1e-6));
  CHECK(first.camera.position.y == Approx(glm::dot(d, north)).margin(1e-6));
  CHECK(first.camera.position.z == Approx(glm::dot(d, up)).margin(1e-6));
  CHECK(first.geodetic.lat == 30.4660);
}

TEST_CASE("frames follow the geodesic between two waypoints and interpolate condition keys",
          "[flight]") {
  const FlightPath path = read_flight_path(tiny / "fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const FrameSpec mid = frame_spec(path, env, 4);  // t = 1.0 s of 2.0
  CHECK(mid.time == Approx(1.0));
  CHECK(mid.geodetic.lat == Approx(30.4670));
  CHECK(mid.geodetic.height == Approx(225.0));
  CHECK(mid.conditions.day_night == Approx(0.5));
  CHECK(mid.conditions.fog.half_distance == Approx(11000.0));
  // The boresight is a unit vector toward the look-at point; axes are orthonormal.
  const dmat3& a = mid.camera.axes;
  CHECK(glm::dot(a[0], a[1]) == Approx(0.0).margin(1e-12));
  CHECK(glm::dot(a[0], a[2]) == Approx(0.0).margin(1e-12));
  CHECK(glm::length(a[1]) == Approx(1.0));
  CHECK(a[2].z > 0.0);  // w points up
  CHECK(mid.attitude.pitch < 0.0);
}

TEST_CASE("bad flight paths fail with file:line:column, key and reason", "[flight][errors]") {
  CHECK(error_with("lat = 30.4660", "lat = 95.0") ==
        "f.toml:17:7: waypoint[1].lat: value 95 is out of range: must be between -90 and 90");
  CHECK(error_with("time = 2.0\nlat", "time = 0.0\nlat") ==
        "f.toml:21:1: waypoint[2].time: two keys at the same time");
  CHECK(
      error_with("time = 0.0\nlat", "time = 3.0\nlat") ==
      "f.toml:21:1: waypoint[2].time: times out of order: must increase from one key to the next");
  CHECK(
      error_with("preset = \"flir\"", "preset = \"radar\"") ==
      "f.toml:13:10: sensor.preset: unknown sensor preset \"radar\" (known: visual, flir, llltv)");
  CHECK(error_with("fps = 3\n", "fps = 3\nfsp = 3\n") == "f.toml:5:1: sequence.fsp: unknown key");
  CHECK(error_with("duration = 2.0\n", "") ==
        "f.toml:2:1: sequence.duration: required key is missing");
  CHECK(error_with("look_at = { lat = 30.4700, lon = -86.5300, height = 25.0 }",
                   "look_at = { lat = 30.4660, lon = -86.5300, height = 300.0 }") ==
        "f.toml:10:11: camera.look_at: the look-at point is at the camera's position at frame 1");
}

TEST_CASE("more bad flight paths fail with their locations", "[flight][errors]") {
  CHECK(error_with("duration = 2.0", "duration = 0.1") ==
        "f.toml:5:12: sequence.duration: the sequence has no frames at this fps");
  CHECK(error_with("look_at = { lat = 30.4700, lon = -86.5300, height = 25.0 }",
                   "look_at = { object = \"hangar\" }") ==
        "f.toml:10:11: camera.look_at.object: the scene has no object \"hangar\" (it has: terrain, "
        "hall, shed, apron)");
  CHECK(error_with("look_at = { lat = 30.4700, lon = -86.5300, height = 25.0 }", "") ==
        "f.toml:7:1: camera: no pointing: give camera.look_at, camera.along_velocity, [[attitude]] "
        "keys, "
        "or a [track] with heading, pitch and roll");
  CHECK(error_with("time = 2.0\nlat", "speed = 10.0\ntime = 2.0\nlat") ==
        "f.toml:22:9: waypoint[2].speed: give time or speed, not both");
  CHECK(
      error_with("height = 150.0", "height_above_terrain = 150.0\nheight = 150.0") ==
      "f.toml:21:1: waypoint[2].height: give one of height (ellipsoidal) or height_above_terrain");
  CHECK(error_with("fps = 3\n", "fps = 3\nstart = \"yesterday\"\n") ==
        "f.toml:5:9: sequence.start: expected an ISO 8601 date and time such as "
        "\"2026-06-21T06:00:00Z\"");
  CHECK(error_with("[sensor]", "[sun]\n\n[sensor]") ==
        "f.toml:12:1: sun: needs sequence.start, the date and time of the flight clock's zero");
  CHECK(
      error_with("day_night = 1.0", "day_night = 1.0\ninterpolation = \"cubic\"") ==
      "f.toml:30:17: condition[1].interpolation: expected \"linear\" or \"smooth\", not \"cubic\"");
  CHECK(error_with("[sensor]", "[track]\nfile = \"log.csv\"\n\n[sensor]") ==
        "f.toml:12:1: track: give either [track] or [[waypoint]] entries, not both");
}

TEST_CASE("a path below the terrain is a warning naming the leg's waypoint", "[flight][errors]") {
  std::string text = test::header(1.0, 20.0, "look_at = { lat = 30.0, lon = -86.0, height = 0.0 }");
  text += test::waypoint(0, 29.99, -86.0, 120) + test::waypoint(10, 29.995, -86.0, 40) +
          test::waypoint(20, 29.999, -86.0, 200);
  const FlightPath path = test::path_from("below-terrain", text);
  Environment env = test::environment_at(30.0, -86.0, 0.0);
  CHECK(path_warnings(path, env).empty());  // flat ground at 0: always above
  // A hill 80 m high between 1 km and 300 m south of the origin.
  env.terrain = {-2000.0, -2000.0, 50.0, 81, 81, {}};
  for (int r = 0; r < 81; ++r)
    for (int c = 0; c < 81; ++c) {
      const double north = -2000.0 + 50.0 * r;
      env.terrain.heights.push_back(north > -1000.0 && north < -300.0 ? 80.0 : 0.0);
    }
  const auto warnings = path_warnings(path, env);
  REQUIRE(warnings.size() == 1);
  const std::string w = warnings[0];
  INFO(w);
  // The camera crosses into the hill on the first leg (waypoint 1 starts at line 18).
  CHECK(w.find("path.toml:18:1: waypoint[1]: the camera is below the terrain in frames ") !=
        std::string::npos);
  // Frames are still formed: a warning, not an error.
  CHECK(frame_specs(path, env).size() == 20);
}

TEST_CASE("a frame's specification does not depend on which other frames are formed", "[flight]") {
  for (const char* name : {"oil-storage-orbit-dusk", "fog-roll-in", "letters-pass"}) {
    const FlightPath path =
        read_flight_path(test::source_dir() / "flightpaths" / (std::string(name) + ".toml"));
    const Environment env = compile_scene(path.scene);
    const auto all = frame_specs(path, env);
    const auto some = frame_specs(path, env, {path.frame_count, 7, 1});
    for (const FrameSpec& s : some) {
      const FrameSpec& a = all[static_cast<std::size_t>(s.frame - 1)];
      CHECK(s.camera.position == a.camera.position);
      CHECK(s.camera.axes == a.camera.axes);
      CHECK(s.camera.tan_half_h == a.camera.tan_half_h);
      CHECK(s.conditions.illumination == a.conditions.illumination);
      CHECK(s.conditions.day_night == a.conditions.day_night);
      CHECK(s.conditions.fog.half_distance == a.conditions.fog.half_distance);
      const FrameSpec one = frame_spec(path, env, s.frame);
      CHECK(one.camera.position == a.camera.position);
      CHECK(one.geodetic.lat == a.geodetic.lat);
    }
  }
}

TEST_CASE("the [render] table sets Frames 2 and 3's choices, and checks them", "[flight][render]") {
  const TomlTable root = read_toml_text(
      "[render]\nantialias = false\nfog = \"per_span_linear\"\nmin_object_pixels = 2.5\n",
      "r.toml");
  const RenderSettings r = read_render_settings(root.table("render"));
  CHECK_FALSE(r.antialias);
  CHECK(r.fog == FogMode::per_span_linear);
  CHECK(r.min_object_pixels == 2.5);
  CHECK(r.curvature);
  auto error_of = [](const std::string& text) {
    try {
      read_render_settings(read_toml_text(text, "r.toml").table("render"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of("[render]\nfog = \"thick\"\n") ==
        "r.toml:2:7: render.fog: unknown fog mode \"thick\" (known: exact, per_span_linear)");
  CHECK(error_of("[render]\nantialias = 1\n") ==
        "r.toml:2:13: render.antialias: expected true or false, found an integer");
  CHECK(error_of("[render]\nalias = true\n") == "r.toml:2:1: render.alias: unknown key");
}
