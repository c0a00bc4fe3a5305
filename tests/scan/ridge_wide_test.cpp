// Hills that hide on a grid of many tiles: a ridge 80 m high across a grid of 17 × 17
// tiles (enough that the view stage looks up the terrain under and before each object in
// its bucket index over the tiles, src/view/plan_index.hpp) hides ten halls beyond it
// from four low sensors in front of it, point sampled and anti-aliased, while the tower
// before each sensor shows. One hall, 440 m long, lies over tiles of two quarters of the
// quadtree over tiles. Another, 840 m long, lies over tiles of both northern quarters:
// from the sensor at east −100 (in the south-western quarter) it goes before its first
// tile, in the north-western quarter, and the ridge's tiles that hide its eastern part
// come later, in the north-eastern quarter, outside the buckets of its footprint; only
// the index's answer for the rectangle between the sensor and it finds them.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "../test_util.hpp"
#include "illuminate/illuminate.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"

using namespace aeoss;

namespace {

/// The scene: a Gaussian ridge (80 m, 40 m spread, level beyond 200 m) along y = 0 over 273 × 273
/// points at 10 m (tiles of 160 m from x, y = −1360; the quadtree over them splits at x = −80), a
/// flat surround, halls at y = 650 from x = −600 to 600 and a long one over x = −300 to
/// −60 at y = 440 (on flat tiles, a tile north of the ridge's), a longer one over x = −420 to
/// 420 at y = 500, towers at y = −200 before each sensor.
std::filesystem::path write_scene() {
  const auto dir = test::scratch_dir("ridge-wide");
  {
    std::ofstream grid(dir / "ground.asc");
    grid << "ncols 273\nnrows 273\nxllcenter -1360.0\nyllcenter -1360.0\ncellsize 10.0\n"
            "nodata_value -9999\n";
    for (int row = 0; row < 273; ++row) {  // north first
      const double y = 1360.0 - 10.0 * row;
      for (int col = 0; col < 273; ++col)
        grid << (col ? " " : "") << (std::abs(y) < 200.0 ? 80.0 * std::exp(-y * y / 3200.0) : 0.0);
      grid << "\n";
    }
  }
  std::ofstream scene(dir / "scene.toml");
  scene << "[scene]\nname = \"ridge-wide\"\norigin = { lat = 30.47, lon = -86.53, height = 20.0 }\n"
           "[terrain]\ngrid = \"ground.asc\"\ntolerance = 0.05\n"
           "size = { east = 6000.0, north = 6000.0 }\n"
           "tones = { day_bright = 110, day_dark = 90, night_bright = 70, night_dark = 60 }\n";
  // One box building (every one has the same tones).
  auto building = [&](const std::string& name, int east, int north, int heading, int length,
                      int width, int height) {
    scene
        << "[[object]]\nmodel = \"box_building\"\nname = \"" << name << "\"\n"
        << "at = { east = " << east << ", north = " << north << " }\nheading = " << heading
        << "\nsize = { length = " << length << ", width = " << width << ", height = " << height
        << " }\n"
        << "tones.roof = { day_bright = 230, day_dark = 150, night_bright = 40, night_dark = 35 }\n"
        << "tones.walls = { day_bright = 200, day_dark = 140, night_bright = 160, night_dark = 150 "
           "}\n";
  };
  for (int k = 0; k < 9; ++k)
    building("hall" + std::to_string(k), -600 + 150 * k, 650, 0, 60, 30, 20);
  building("hall-long", -280, 440, 90, 440, 30, 20);
  building("hall-wide", 0, 500, 90, 840, 20, 20);
  for (const int east : {-500, -100, 100, 500})
    building("tower" + std::to_string(east), east, -200, 0, 8, 8, 30);
  return dir / "scene.toml";
}

Camera sensor_at(double east) {
  return test::camera_along(dvec3(east, -280.0, 20.0), glm::normalize(dvec3(0.0, 530.0, -10.0)),
                            35.0, 320, 160);
}

}  // namespace

TEST_CASE("a ridge hides the halls beyond it on a grid of many tiles", "[scan][terrain]") {
  const Environment env = compile_scene(write_scene());
  REQUIRE(env.tiles.size() == 17u * 17u);
  std::set<std::uint32_t> halls;
  for (std::uint32_t o = 0; o < env.objects.size(); ++o)
    if (env.objects[o].name.rfind("hall", 0) == 0) halls.insert(o);
  REQUIRE(halls.size() == 11u);
  Conditions conditions;
  conditions.illumination = glm::normalize(dvec3(0.3, -0.5, 0.8));
  const SceneTones tones = scene_tones(env, conditions);
  for (const double east : {-500.0, -100.0, 100.0, 500.0}) {
    const Camera camera = sensor_at(east);
    INFO("sensor at east " << east);
    std::uint32_t tower = 0;
    for (std::uint32_t o = 0; o < env.objects.size(); ++o)
      if (env.objects[o].name == "tower" + std::to_string(static_cast<int>(east))) tower = o;
    REQUIRE(tower > 0);
    // Point sampled: no element holds a hall's face; the tower's faces hold some.
    const VisibleFrame point = render_visible(env, tones, camera, {}, false, true);
    FaceIdImage face;
    DepthImage depth;
    point_visibility(point.vas, point.view, camera, face, depth);
    long hall_elements = 0, tower_elements = 0;
    for (const unsigned f : face.pixels) {
      if (f == no_face) continue;
      hall_elements += halls.count(env.faces[f].object) ? 1 : 0;
      tower_elements += env.faces[f].object == tower ? 1 : 0;
    }
    CHECK(hall_elements == 0);
    CHECK(tower_elements > 100);
    // Anti-aliased: the halls' spans cover nothing but rounding (an element the ridge
    // covers with shares summing to a hair under 1 takes the rest from the next face
    // drawn there).
    const VisibleFrame aa = render_visible(env, tones, camera, {}, true, true);
    double hall_coverage = 0.0;
    for (const Span& s : aa.vas.spans)
      if (halls.count(aa.view.polygons[s.polygon].object))
        hall_coverage += static_cast<double>(s.coverage) * s.count;
    CHECK(hall_coverage < 1e-3);
  }
}
