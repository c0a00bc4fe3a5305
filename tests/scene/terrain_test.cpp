// Terrain grids: reading ESRI ASCII grids, heights at grid points, the coplanar merge
// (never moves the surface by more than the tolerance, leaves no crack, and makes a flat
// or gently sloped area a handful of faces) and bad grid files.
#include "scene/terrain.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <sstream>

#include "../test_util.hpp"
#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

std::string grid_text(int cols, int rows, double x, double y, double cell,
                      const std::function<double(double, double)>& h, bool centre = true) {
  std::ostringstream s;
  s << "ncols " << cols << "\nnrows " << rows << "\n"
    << (centre ? "xllcenter " : "xllcorner ") << x << "\n"
    << (centre ? "yllcenter " : "yllcorner ") << y << "\ncellsize " << cell << "\n";
  s.precision(17);
  const double first = centre ? 0.0 : cell / 2;  // samples sit at cell centres
  for (int r = rows - 1; r >= 0; --r) {
    for (int c = 0; c < cols; ++c)
      s << (c ? " " : "") << h(x + first + c * cell, y + first + r * cell);
    s << "\n";
  }
  return s.str();
}

std::string grid_scene(const std::string& extra) {
  return "[scene]\nname = \"g\"\norigin = { lat = 30.0, lon = -86.0, height = 5.0 }\n"
         "[terrain]\ngrid = \"ground.asc\"\n"
         "tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }\n" +
         extra;
}

/// The terrain's faces: its objects (one per tile, one per surround face) come first and
/// hold consecutive faces.
Object terrain_all(const Environment& env) {
  Object t = env.objects.at(0);
  t.face_count = 0;
  for (const Object& o : env.objects)
    if (o.layer == Layer::terrain) t.face_count += o.face_count;
  return t;
}

/// The compiled terrain's height under (x, y): the plane of the face whose plan contains it.
double compiled_height(const Environment& env, double x, double y) {
  const Object t = terrain_all(env);
  for (std::uint32_t f = t.first_face; f < t.first_face + t.face_count; ++f) {
    const Face& face = env.faces[f];
    bool inside = true;
    for (std::size_t k = 0; k < face.vertices.size() && inside; ++k) {
      const dvec3 a = env.vertices[face.vertices[k]],
                  b = env.vertices[face.vertices[(k + 1) % face.vertices.size()]];
      if ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x) < -1e-9) inside = false;
    }
    if (inside) return (face.offset - face.normal.x * x - face.normal.y * y) / face.normal.z;
  }
  return std::nan("");
}

/// Every edge of the terrain is shared by two faces (in opposite directions) unless it
/// lies on the grid's outer edge: no crack, no T-junction.
bool crack_free(const Environment& env, const HeightField& f) {
  // Edges by their end points' positions: the tiles are objects of their own and do not
  // share vertex indices with each other.
  using Point = std::tuple<double, double, double>;
  std::map<std::pair<Point, Point>, int> edges;
  const Object t = terrain_all(env);
  auto at = [&](std::uint32_t v) {
    const dvec3& p = env.vertices[v];
    return Point{p.x, p.y, p.z};
  };
  for (std::uint32_t i = t.first_face; i < t.first_face + t.face_count; ++i) {
    const auto& v = env.faces[i].vertices;
    for (std::size_t k = 0; k < v.size(); ++k) ++edges[{at(v[k]), at(v[(k + 1) % v.size()])}];
  }
  const double x1 = f.west + (f.columns - 1) * f.spacing, y1 = f.south + (f.rows - 1) * f.spacing;
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    if (edges.count({e.second, e.first})) continue;
    const auto [ax, ay, az] = e.first;
    const auto [bx, by, bz] = e.second;
    const bool outer =
        (ax == bx && (ax == f.west || ax == x1)) || (ay == by && (ay == f.south || ay == y1));
    if (!outer) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("grid heights are exact at the grid points and fill Environment::terrain",
          "[scene][terrain]") {
  const auto dir = scratch_dir("terrain-exact");
  auto h = [](double x, double y) { return 3.0 * std::sin(x / 37.0) + 0.01 * y + 0.125; };
  write_file(dir / "ground.asc",
             grid_text(21, 17, -100.0, -80.0, 10.0, h, false));  // corner registration
  write_file(dir / "scene.toml", grid_scene(""));
  const Environment env = compile_scene(dir / "scene.toml");
  const HeightField& f = env.terrain;
  REQUIRE(f.columns == 21);
  REQUIRE(f.rows == 17);
  CHECK(f.west == -95.0);  // xllcorner + cellsize / 2: samples at cell centres
  CHECK(f.south == -75.0);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.columns; ++c) {
      const double x = f.west + c * f.spacing, y = f.south + r * f.spacing;
      CHECK(f.heights[static_cast<std::size_t>(r * f.columns + c)] ==
            Approx(h(x, y)).margin(1e-12));
      CHECK(f.height_at(x, y) == Approx(h(x, y)).margin(1e-12));
    }
  CHECK(env.objects[0].layer == Layer::terrain);
}

TEST_CASE("heights = ellipsoidal subtracts the origin's height", "[scene][terrain]") {
  const auto dir = scratch_dir("terrain-ellipsoidal");
  write_file(dir / "ground.asc",
             grid_text(3, 3, 0.0, 0.0, 10.0, [](double, double) { return 12.0; }));
  write_file(dir / "scene.toml", grid_scene("heights = \"ellipsoidal\"\n"));
  CHECK(compile_scene(dir / "scene.toml").terrain.height_at(5.0, 5.0) == Approx(7.0));
}

TEST_CASE("the merge never moves the surface by more than the tolerance and leaves no crack",
          "[scene][terrain]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  // Rolling hills, a level plateau and a planar ramp, with small noise on the hills.
  auto h = [&](double x, double y) {
    if (x < 100.0) return 2.0;                       // plateau
    if (x < 200.0) return 2.0 + 0.05 * (x - 100.0);  // 5 % ramp
    return 7.0 + 2.0 * std::sin(x / 23.0) * std::cos(y / 31.0);
  };
  std::ostringstream grid;
  const int cols = 41, rows = 31;
  grid << "ncols " << cols << "\nnrows " << rows << "\nxllcenter 0\nyllcenter 0\ncellsize 10\n";
  std::vector<double> values(static_cast<std::size_t>(cols * rows));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      values[static_cast<std::size_t>(r * cols + c)] =
          h(c * 10.0, r * 10.0) + (c * 10 >= 200 ? noise(rng) : 0.0);
  grid.precision(17);
  for (int r = rows - 1; r >= 0; --r) {
    for (int c = 0; c < cols; ++c)
      grid << (c ? " " : "") << values[static_cast<std::size_t>(r * cols + c)];
    grid << "\n";
  }
  for (double tolerance : {0.0, 0.05, 0.3}) {
    INFO("tolerance " << tolerance);
    const auto dir = scratch_dir("terrain-merge");
    write_file(dir / "ground.asc", grid.str());
    write_file(dir / "scene.toml", grid_scene("tolerance = " + std::to_string(tolerance) + "\n"));
    const CompiledScene c = compile_scene_report(dir / "scene.toml");
    const HeightField& f = c.env.terrain;
    CHECK(c.report.terrain.cells == 40 * 30);
    CHECK(c.report.terrain.unmerged_faces == 2 * 40 * 30);
    CHECK(c.report.terrain.faces == static_cast<int>(terrain_all(c.env).face_count));
    CHECK(c.report.terrain.largest_shift <= tolerance + 1e-12);
    CHECK(crack_free(c.env, f));
    std::uniform_real_distribution<double> ux(0.0, 400.0), uy(0.0, 300.0);
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double x = ux(rng), y = uy(rng);
      const double z = compiled_height(c.env, x, y);
      REQUIRE(std::isfinite(z));
      worst = std::max(worst, std::abs(z - reference_height(f, x, y)));
    }
    CHECK(worst <= tolerance + 1e-9);
    // Grid points too: every one, including the merged ones.
    for (int r = 0; r < rows; ++r)
      for (int col = 0; col < cols; ++col)
        CHECK(std::abs(compiled_height(c.env, col * 10.0, r * 10.0) -
                       values[static_cast<std::size_t>(r * cols + col)]) <= tolerance + 1e-9);
    // The plateau and the ramp (the western half) merge even without tolerance.
    CHECK(c.report.terrain.faces < c.report.terrain.unmerged_faces * 2 / 3);
  }
}

TEST_CASE("a flat or gently sloped grid becomes a handful of faces", "[scene][terrain]") {
  const auto dir = scratch_dir("terrain-flat");
  // A 1 % slope with heights rounded to the centimetre, as survey grids are.
  write_file(dir / "ground.asc", grid_text(101, 81, -500.0, -400.0, 10.0, [](double x, double y) {
               return std::round((0.01 * x - 0.004 * y) * 100) / 100;
             }));
  write_file(dir / "scene.toml", grid_scene("tolerance = 0.02\n"));
  const CompiledScene c = compile_scene_report(dir / "scene.toml");
  CHECK(c.report.terrain.cells == 8000);
  // One face per whole tile of 16 × 16 cells (6 × 5 of them), a few per part tile at the
  // grid's north and east edges: instead of 16 000.
  CHECK(c.report.terrain.faces <= 60);
  CHECK(c.report.terrain.largest_shift <= 0.02);
  CHECK(crack_free(c.env, c.env.terrain));
}

TEST_CASE("classes and slope give terrain faces their tones; a surround extends the grid",
          "[scene][terrain]") {
  const auto dir = scratch_dir("terrain-classes");
  write_file(dir / "ground.asc", grid_text(11, 11, -50.0, -50.0, 10.0, [](double x, double) {
               return x > 20.0 ? (x - 20.0) : 0.0;  // level, then a 45 degree bank in the east
             }));
  write_file(dir / "classes.asc", grid_text(11, 11, -50.0, -50.0, 10.0,
                                            [](double, double y) { return y < 0 ? 1.0 : 2.0; }));
  write_file(
      dir / "scene.toml",
      grid_scene(
          "classes = \"classes.asc\"\n"
          "class_tones.2 = { day_bright = 50, day_dark = 50, night_bright = 50, night_dark = 50 }\n"
          "steep = { slope = 30.0, tones = { day_bright = 99, day_dark = 99, night_bright = 99, "
          "night_dark = 99 } }\n"
          "size = { east = 1000.0, north = 1000.0 }\n"));
  const Environment env = compile_scene(dir / "scene.toml");
  const Object t = terrain_all(env);
  int steep = 0, north = 0, south = 0;
  for (std::uint32_t f = t.first_face; f < t.first_face + t.face_count; ++f) {
    const Face& face = env.faces[f];
    dvec3 c(0.0);
    for (std::uint32_t v : face.vertices) c += env.vertices[v];
    c /= static_cast<double>(face.vertices.size());
    if (std::abs(c.x) > 50.0 || std::abs(c.y) > 50.0) continue;  // the surround
    if (face.normal.z < std::cos(30.0 * degrees)) {
      CHECK(face.tones.day_bright == 99.0f);
      ++steep;
    } else if (c.y > 0) {
      CHECK(face.tones.day_bright == 50.0f);
      ++north;
    } else {
      CHECK(face.tones.day_bright == 1.0f);
      ++south;
    }
  }
  CHECK(steep > 0);
  CHECK(north > 0);
  CHECK(south > 0);
  // The surround reaches the rectangle: a point far outside the grid is covered.
  CHECK(std::isfinite(compiled_height(env, 400.0, -450.0)));
  CHECK(std::isfinite(compiled_height(env, -480.0, 470.0)));
  CHECK(std::isfinite(compiled_height(env, 480.0, 0.0)));
}

TEST_CASE("height bands give higher faces their tones", "[scene][terrain]") {
  const auto dir = scratch_dir("terrain-bands");
  write_file(dir / "ground.asc",
             grid_text(11, 3, 0.0, 0.0, 10.0, [](double x, double) { return 0.001 * x * x; }));
  const std::string bands =
      "bands = [{ above = 3.0, tones = { day_bright = 30, day_dark = 30, night_bright = 30, "
      "night_dark = 30 } },\n"
      "         { above = 7.0, tones = { day_bright = 70, day_dark = 70, night_bright = 70, "
      "night_dark = 70 } }]\n";
  write_file(dir / "scene.toml", grid_scene("tolerance = 0.0\n" + bands));
  const Environment env = compile_scene(dir / "scene.toml");
  const Object t = terrain_all(env);
  std::set<float> seen;
  for (std::uint32_t f = t.first_face; f < t.first_face + t.face_count; ++f) {
    const Face& face = env.faces[f];
    double z = 0.0;
    for (std::uint32_t v : face.vertices) z += env.vertices[v].z;
    z /= static_cast<double>(face.vertices.size());
    const float expected = z > 7.0 ? 70.0f : z > 3.0 ? 30.0f : 1.0f;
    CHECK(face.tones.day_bright == expected);
    seen.insert(face.tones.day_bright);
  }
  CHECK(seen.size() == 3);
  const std::string falling =
      "bands = [{ above = 3.0, tones = { day_bright = 3, day_dark = 3, night_bright = 3, "
      "night_dark = 3 } },\n"
      "         { above = 2.0, tones = { day_bright = 3, day_dark = 3, night_bright = 3, "
      "night_dark = 3 } }]\n";
  CHECK(error_of(grid_scene(falling), (dir / "scene.toml").string())
            .find("terrain.bands[2].above: bands must rise in height") != std::string::npos);
}

TEST_CASE("bad grid files name the grid file and line", "[scene][terrain][errors]") {
  const auto dir = scratch_dir("terrain-bad");
  write_file(dir / "scene.toml", grid_scene(""));
  const std::string file = (dir / "ground.asc").string();
  auto error = [&](const std::string& grid) {
    write_file(dir / "ground.asc", grid);
    try {
      compile_scene(dir / "scene.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string header = "ncols 3\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 10\n";
  CHECK(error(header + "1 2 3\n4 5 6\n7 8 9\n") == file + ":8:1: nrows: more rows than nrows = 2");
  CHECK(error(header + "1 2 3\n") == file + ":6:1: nrows: expected 2 rows (nrows), found 1");
  CHECK(error(header + "1 2 3\n4 5\n") ==
        file + ":7:1: row 2: expected 3 heights (ncols), found 2");
  CHECK(error(header + "1 2 x\n4 5 6\n") == file + ":6:1: row 1: expected a number, found \"x\"");
  CHECK(error("ncols 3\nnrows 2\nxllcenter 0\nyllcenter 0\n1 2 3\n4 5 6\n") ==
        file + ":5:1: cellsize: grid header is missing cellsize");
  CHECK(error("ncols 3.5\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 10\n1 2 3\n4 5 6\n") ==
        file + ":1:1: ncols: must be a whole number from 2 to 100000");
  CHECK(error("ncols 3\nnrows 2\nxllcentre 0\nyllcenter 0\ncellsize 10\n1 2 3\n4 5 6\n") ==
        file + ":3:1: xllcentre: unknown grid header key");
  CHECK(error("ncols 3\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 10\nnodata_value -9999\n1 2 "
              "3\n4 -9999 6\n") ==
        file + ":8:1: row 2: no-data height in column 2: the terrain needs every height");
  std::filesystem::remove(dir / "ground.asc");
  CHECK(error_of(grid_scene(""), (dir / "scene.toml").string())
            .find("terrain.grid: cannot open grid file") != std::string::npos);
}
