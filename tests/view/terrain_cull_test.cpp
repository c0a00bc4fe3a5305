// Terrain tiles culled by the view volume through a quadtree over them: the view stage
// skips a tile only where box_outside holds for the tile's own bounds, on a grid of
// 32 × 32 tiles seen from low cameras looking many ways.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "../test_util.hpp"
#include "scene/priority.hpp"
#include "scene/scene.hpp"
#include "scene/terrain_levels.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

/// Rolling ground of 513 × 513 points at 10 m (32 × 32 tiles), with its levels, each
/// tile at its coarsest.
Environment rolling_ground() {
  HeightField f;
  f.spacing = 10.0;
  f.columns = f.rows = 513;
  f.west = f.south = -2560.0;
  f.heights.resize(static_cast<std::size_t>(f.columns) * static_cast<std::size_t>(f.rows));
  for (int j = 0; j < f.rows; ++j)
    for (int i = 0; i < f.columns; ++i)
      f.heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.columns) +
                static_cast<std::size_t>(i)] =
          40.0 * std::sin(i / 37.0) * std::cos(j / 23.0) + 15.0 * std::sin((i + 2 * j) / 11.0);
  TerrainTones tones;
  tones.tones = FourTones{120, 90, 70, 60};
  Environment env;
  auto levels = std::make_shared<TerrainLevels>(build_terrain_levels(f, tones, 0.5));
  env.terrain = std::move(f);
  append_terrain_levels(env, std::move(levels), {});
  build_priority(env);
  return env;
}

Camera low_camera(const HeightField& f, double east, double north, double heading, double down) {
  const dvec3 u(std::sin(heading) * std::cos(down), std::cos(heading) * std::cos(down),
                -std::sin(down));
  return test::camera_along(dvec3(east, north, f.height_at(east, north) + 30.0), u, 20.0, 160, 120);
}

}  // namespace

TEST_CASE("terrain tiles are culled by the view volume exactly where their own bounds are outside",
          "[view][terrain]") {
  const Environment env = rolling_ground();
  REQUIRE(env.tiles.size() == 32u * 32u);
  const std::vector<float> tones(env.faces.size(), 100.0f);
  int cameras = 0, culled_somewhere = 0;
  for (const double east : {-2400.0, -300.0, 0.0, 1700.0})
    for (const double north : {-2200.0, 40.0, 2300.0})
      for (int h = 0; h < 8; ++h)
        for (const double down : {0.02, 0.3}) {
          const Camera camera =
              low_camera(env.terrain, east, north, h * 3.14159265358979 / 4, down);
          // The clusters box_outside finds outside, one by one.
          int outside = 0;
          for (const Cluster& c : env.clusters)
            outside += box_outside(camera, c.bounds_min, c.bounds_max) ? 1 : 0;
          const View view = build_view(env, tones, camera);
          INFO("camera at " << east << ", " << north << ", heading " << h * 45 << "°, down "
                            << down);
          CHECK(view.stats.culled_cluster_units == outside);
          ++cameras;
          culled_somewhere += outside > static_cast<int>(env.clusters.size()) / 2 ? 1 : 0;
        }
  // Most cameras see a small part of the grid: most tiles are culled.
  CHECK(culled_somewhere > cameras / 2);
}
