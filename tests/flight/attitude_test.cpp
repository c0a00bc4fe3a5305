// Attitude: orthonormal station point axes from every pointing mode and through
// quaternion interpolation; look-at targets at the image centre.
#include "flight/attitude.hpp"

#include <catch2/catch.hpp>
#include <iostream>

#include "flight_test_util.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

/// Largest departure of the axes from an orthonormal set with w = v × u (the seed's
/// u boresight, v right, w up).
double frame_error(const dmat3& a) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) e = std::max(e, std::abs(glm::length(a[i]) - 1.0));
  e = std::max({e, std::abs(glm::dot(a[0], a[1])), std::abs(glm::dot(a[0], a[2])),
                std::abs(glm::dot(a[1], a[2]))});
  return std::max(e, glm::length(glm::cross(a[1], a[0]) - a[2]));
}

}  // namespace

TEST_CASE("heading, pitch and roll give the seed's axes and come back", "[flight][attitude]") {
  const dmat3 level = axes_from_attitude({0.0, 0.0, 0.0});
  CHECK(glm::length(level[0] - dvec3(0, 1, 0)) < 1e-15);  // u north
  CHECK(glm::length(level[1] - dvec3(1, 0, 0)) < 1e-15);  // v east (right)
  CHECK(glm::length(level[2] - dvec3(0, 0, 1)) < 1e-15);  // w up
  const dmat3 east_down = axes_from_attitude({90.0, -30.0, 0.0});
  CHECK(east_down[0].x == Approx(std::cos(30 * degrees)));
  CHECK(east_down[0].z == Approx(-0.5));
  // Roll right side down: v tilts below the horizon.
  CHECK(axes_from_attitude({0.0, 0.0, 20.0})[1].z == Approx(-std::sin(20 * degrees)));
  for (double h : {0.0, 45.0, 181.0, 359.0})
    for (double p : {-80.0, -10.0, 0.0, 30.0})
      for (double r : {-170.0, -5.0, 0.0, 60.0}) {
        const Attitude back = attitude_from_axes(axes_from_attitude({h, p, r}));
        CHECK(back.heading == Approx(h).margin(1e-9));
        CHECK(back.pitch == Approx(p).margin(1e-9));
        CHECK(back.roll == Approx(r).margin(1e-9));
      }
}

TEST_CASE("quaternion interpolation keeps orthonormal frames and meets its keys",
          "[flight][attitude]") {
  const std::vector<Attitude> keys{{10, -20, 0}, {200, 40, 90}, {350, -85, -170}, {5, 0, 30}};
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const dmat3 a = axes_from_attitude(keys[k]), b = axes_from_attitude(keys[k + 1]);
    CHECK(glm::length(interpolate_axes(a, b, 0.0)[0] - a[0]) < 1e-12);
    CHECK(glm::length(interpolate_axes(a, b, 1.0)[2] - b[2]) < 1e-12);
    // Slerp turns at a constant rate: equal steps in fraction, equal angles.
    double first_step = -1.0;
    for (int i = 0; i <= 100; ++i) {
      const dmat3 m = interpolate_axes(a, b, i / 100.0);
      worst = std::max(worst, frame_error(m));
      if (i == 0) continue;
      const dquat q0 = quaternion_from_axes(interpolate_axes(a, b, (i - 1) / 100.0));
      const double step =
          2.0 * std::acos(std::min(1.0, std::abs(glm::dot(q0, quaternion_from_axes(m)))));
      if (first_step < 0.0) first_step = step;
      CHECK(step == Approx(first_step).epsilon(1e-6));
    }
  }
  std::cout << "figure: largest departure from an orthonormal frame over interpolated attitudes: "
            << worst << "\n";
  CHECK(worst < 1e-12);
}

TEST_CASE("keyed attitude frames are orthonormal and hit their keys", "[flight][attitude]") {
  std::string text = test::header(10.0, 30.0, "");
  text += test::waypoint(0, 30.0, -86.0, 500) + test::waypoint(30, 30.01, -86.0, 500);
  text += "\n[[attitude]]\ntime = 0\nheading = 10\npitch = -20\ninterpolation = \"smooth\"\n";
  text += "\n[[attitude]]\ntime = 10\nheading = 120\npitch = 10\nroll = 45\n";
  text += "\n[[attitude]]\ntime = 20\nheading = 300\npitch = -60\nroll = -10\n";
  const FlightPath path = test::path_from("keyed-attitude", text);
  const Environment env = test::environment_at(30.0, -86.0, 0.0);
  const auto specs = frame_specs(path, env);
  double worst = 0.0;
  for (const FrameSpec& s : specs) worst = std::max(worst, frame_error(s.camera.axes));
  CHECK(worst < 1e-12);
  const FrameSpec at10 = specs[100];  // frame 101, t = 10 s
  CHECK(at10.attitude.heading == Approx(120).margin(1e-9));
  CHECK(at10.attitude.pitch == Approx(10).margin(1e-9));
  CHECK(at10.attitude.roll == Approx(45).margin(1e-9));
  CHECK(specs.back().attitude.heading == Approx(300).margin(1e-9));  // holds after the last key
  // Smooth: equal steps around the key at t = 0 are small, then grow.
  const double first_step = std::acos(glm::dot(specs[0].camera.axes[0], specs[1].camera.axes[0]));
  const double mid_step = std::acos(glm::dot(specs[50].camera.axes[0], specs[51].camera.axes[0]));
  CHECK(first_step < 0.05 * mid_step);
}

TEST_CASE("along the velocity: level heading of the ground track, depressed",
          "[flight][attitude]") {
  std::string text = test::header(10.0, 20.0, "along_velocity = { depression = 12.0 }");
  text += test::waypoint(0, 30.0, -86.0, 500) + test::waypoint(20, 30.0, -85.98, 600);
  const FlightPath path = test::path_from("along-velocity", text);
  const Environment env = test::environment_at(30.0, -86.0, 0.0);
  for (const FrameSpec& s : frame_specs(path, env)) {
    CHECK(s.attitude.pitch == Approx(-12.0).margin(1e-9));
    CHECK(s.attitude.heading == Approx(90.0).margin(0.02));  // due east, the geodesic's azimuth
    CHECK(std::abs(s.attitude.roll) < 1e-9);
    CHECK(frame_error(s.camera.axes) < 1e-12);
  }
}

TEST_CASE("a look-at target lands on the image centre", "[flight][attitude]") {
  for (const char* name : {"missile-complex-fly-in", "letters-pass", "oil-storage-orbit-dusk",
                           "house-24h", "oil-storage-survey-log"}) {
    const FlightPath path =
        read_flight_path(test::source_dir() / "flightpaths" / (std::string(name) + ".toml"));
    const Environment env = compile_scene(path.scene);
    dvec3 target;
    if (path.pointing == Pointing::look_at_object) {
      const auto it = std::find_if(env.objects.begin(), env.objects.end(),
                                   [&](const Object& o) { return o.name == path.look_at_object; });
      REQUIRE(it != env.objects.end());
      target = it->centroid;
    } else {
      REQUIRE(path.pointing == Pointing::look_at_point);
      // Independently of the interpreter: the look-at point through GeographicLib's
      // ECEF and a hand-made ENU rotation.
      const dvec3 d = to_ecef(path.look_at) - to_ecef(env.origin);
      const double la = env.origin.lat * degrees, lo = env.origin.lon * degrees;
      target = {glm::dot(d, dvec3(-std::sin(lo), std::cos(lo), 0)),
                glm::dot(d, dvec3(-std::sin(la) * std::cos(lo), -std::sin(la) * std::sin(lo),
                                  std::cos(la))),
                glm::dot(d, dvec3(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo),
                                  std::sin(la)))};
    }
    double worst = 0.0;
    for (const FrameSpec& s : frame_specs(path, env)) {
      const dvec3 st = to_station(s.camera, target);
      REQUIRE(st.x > 0.0);
      const ScreenVertex px = project(s.camera, st);
      worst = std::max(
          {worst, std::abs(px.x - s.camera.width / 2.0), std::abs(px.y - s.camera.height / 2.0)});
      CHECK(frame_error(s.camera.axes) < 1e-12);
    }
    std::cout << "figure: " << name << ": look-at target at most " << worst
              << " px from the image centre\n";
    CHECK(worst <= 0.5);
  }
}
