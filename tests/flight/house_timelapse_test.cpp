// The shipped 24-hour time-lapse of the house: the roof and the walls trade brightness
// once at dawn and once at dusk, with no flicker in between.
#include <catch2/catch.hpp>
#include <iostream>

#include "flight_test_util.hpp"
#include "illuminate/illuminate.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

TEST_CASE("the house's roof and walls change order of brightness exactly once per transition",
          "[flight][sun][timelapse]") {
  const FlightPath path = read_flight_path(test::source_dir() / "flightpaths/house-24h.toml");
  const Environment env = compile_scene(path.scene);
  REQUIRE(path.sun);
  REQUIRE(path.time_lapse * path.frame_count / path.fps == Approx(86400.0));
  const auto house = std::find_if(env.objects.begin(), env.objects.end(),
                                  [](const Object& o) { return o.name == "house"; });
  REQUIRE(house != env.objects.end());

  const auto specs = frame_specs(path, env);
  // The camera stays still while the day passes.
  CHECK(glm::length(specs.front().camera.position - specs.back().camera.position) == 0.0);

  std::vector<int> sign;      // +1 roof brighter, −1 walls brighter, per frame
  std::vector<double> local;  // local clock hours (start is local midnight)
  for (const FrameSpec& s : specs) {
    double roof = 0, walls = 0;
    int n_roof = 0, n_walls = 0;
    for (std::uint32_t f = house->first_face; f < house->first_face + house->face_count; ++f) {
      const Face& face = env.faces[f];
      const float tone = illuminated_tone(face.tones, face.normal, s.conditions);
      if (face.normal.z > 0.3) {
        roof += tone;
        ++n_roof;
      } else if (std::abs(face.normal.z) < 0.3) {
        walls += tone;
        ++n_walls;
      }
    }
    REQUIRE(n_roof > 0);
    REQUIRE(n_walls > 0);
    const double difference = roof / n_roof - walls / n_walls;
    REQUIRE(difference != 0.0);
    sign.push_back(difference > 0 ? 1 : -1);
    local.push_back(s.flight_time / 3600.0);
  }
  std::vector<std::size_t> changes;
  for (std::size_t i = 1; i < sign.size(); ++i)
    if (sign[i] != sign[i - 1]) changes.push_back(i);
  std::cout << "figure: house time-lapse: order changes at frames";
  for (auto i : changes)
    std::cout << " " << specs[i].frame << " (" << local[i] << " h, day/night "
              << specs[i].conditions.day_night << ")";
  std::cout << "\n";
  REQUIRE(changes.size() == 2);
  CHECK(sign.front() == -1);  // midnight: the walls are brighter
  // The first change at dawn, the second at dusk, each within the twilight band.
  CHECK(local[changes[0]] > 4.0);
  CHECK(local[changes[0]] < 8.0);
  CHECK(local[changes[1]] > 19.0);
  CHECK(local[changes[1]] < 22.0);
  for (auto i : changes) {
    CHECK(specs[i].conditions.day_night > 0.0);
    CHECK(specs[i].conditions.day_night < 1.0);
  }
}
