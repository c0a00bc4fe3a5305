// Terrain detail by screen-space error (scene/terrain_levels.hpp, app/frame_terrain.hpp):
// every block's faces stay within its stated height error of the grid, blocks of
// different sizes meet without a crack, each frame draws the coarsest blocks its
// viewpoint allows, and a frame's terrain does not depend on the frames before it.
#include "scene/terrain_levels.hpp"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <tuple>

#include "../test_util.hpp"
#include "analysis/truth.hpp"
#include "app/frame_terrain.hpp"
#include "app/truth_verb.hpp"
#include "core/error.hpp"
#include "scene/priority.hpp"
#include "scene/scene.hpp"
#include "scene/solid_builder.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

/// A rough grid of 70 × 53 points (5 × 4 tiles; the last column of tiles is 5 cells wide
/// and the last row 4 cells tall), 10 m spacing: hills plus seeded noise.
HeightField rough_field() {
  HeightField f;
  f.west = -345.0;
  f.south = -260.0;
  f.spacing = 10.0;
  f.columns = 70;
  f.rows = 53;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1.5, 1.5);
  for (int j = 0; j < f.rows; ++j)
    for (int i = 0; i < f.columns; ++i)
      f.heights.push_back(30.0 * std::sin(i / 9.0) * std::cos(j / 7.0) + 0.2 * i + noise(rng));
  return f;
}

double at(const HeightField& f, int i, int j) {
  return f.heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.columns) +
                   static_cast<std::size_t>(i)];
}

/// The height of the plane through a triangle's corners at (x, y), and whether (x, y)
/// lies inside the triangle in plan (edges included).
bool on_triangle(const dvec3& a, const dvec3& b, const dvec3& c, double x, double y, double& z) {
  auto edge = [](const dvec3& p, const dvec3& q, double px, double py) {
    return (q.x - p.x) * (py - p.y) - (q.y - p.y) * (px - p.x);
  };
  const double e0 = edge(a, b, x, y), e1 = edge(b, c, x, y), e2 = edge(c, a, x, y);
  const double tol = 1e-9;
  if (e0 < -tol || e1 < -tol || e2 < -tol) return false;
  const double area = edge(a, b, c.x, c.y);
  if (std::abs(area) < 1e-9) return false;  // collinear corners
  z = (e1 * a.z + e2 * b.z + e0 * c.z) / area;
  return true;
}

struct Box {
  int i0, j0, i1, j1;
};
Box box_of(const HeightField& f, int tiles_east, int t) {
  const int i0 = t % tiles_east * 16, j0 = t / tiles_east * 16;
  return {i0, j0, std::min(i0 + 16, f.columns - 1), std::min(j0 + 16, f.rows - 1)};
}

Camera camera_at(const dvec3& position, double heading_deg, double down_deg) {
  Camera c;
  c.position = position;
  const double h = heading_deg * 3.14159265358979 / 180.0, d = down_deg * 3.14159265358979 / 180.0;
  const dvec3 u(std::sin(h) * std::cos(d), std::cos(h) * std::cos(d), -std::sin(d));
  const dvec3 v(std::cos(h), -std::sin(h), 0.0);
  c.axes = dmat3(u, v, glm::cross(v, u));
  c.tan_half_h = std::tan(20.0 * 3.14159265358979 / 180.0);
  c.tan_half_v = c.tan_half_h * 0.75;
  c.width = 640;
  c.height = 480;
  return c;
}

/// Selections to test the faces with: every tile at each level, then random split masks
/// (`count` of them).
std::vector<TerrainSelection> selections(const TerrainLevels& l, int count) {
  std::vector<TerrainSelection> out;
  for (int level = 0; level <= terrain_coarsest_level; ++level)
    out.push_back(
        uniform_selection(l, std::vector<std::uint8_t>(static_cast<std::size_t>(l.tiles()),
                                                       static_cast<std::uint8_t>(level))));
  std::mt19937_64 rng(5);
  for (int k = 0; k < count; ++k) {
    TerrainSelection s(static_cast<std::size_t>(l.tiles()));
    // Sparser splits below the tile, so that large and small blocks meet.
    for (TileSplit& t : s)
      for (int slot = 0; slot < terrain_tile_blocks; ++slot)
        if (rng() % (slot == 0 ? 4 : 3) != 0) t.set(slot);
    out.push_back(s);
  }
  return out;
}

int level_of(int size) { return std::countr_zero(static_cast<unsigned>(size)); }

/// The faces are closed over [x0, x1] × [y0, y1]: every edge but the rectangle's sides is
/// shared, the other way round, by exactly one other face; every face is planar; and the
/// faces cover the rectangle once.
void check_closed(const std::vector<TerrainFace>& faces, double x0, double x1, double y0,
                  double y1) {
  using Point = std::tuple<double, double, double>;
  std::map<std::pair<Point, Point>, int> edges;
  double area = 0.0;
  for (const TerrainFace& face : faces) {
    const std::size_t n = face.corners.size();
    for (std::size_t k = 0; k < n; ++k) {
      const dvec3 &p = face.corners[k], &q = face.corners[(k + 1) % n];
      ++edges[{{p.x, p.y, p.z}, {q.x, q.y, q.z}}];
      area += (p.x * q.y - q.x * p.y) / 2.0;
    }
    // Planar: every corner on the plane (Newell's normal).
    dvec3 normal(0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const dvec3 &p = face.corners[k], &q = face.corners[(k + 1) % n];
      normal +=
          dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    normal = glm::normalize(normal);
    for (const dvec3& c : face.corners)
      CHECK(std::abs(glm::dot(normal, c - face.corners[0])) < 1e-9);
  }
  int open = 0;
  for (const auto& [edge, count] : edges) {
    CHECK(count == 1);
    const auto& [p, q] = edge;
    const bool boundary =
        (std::get<0>(p) == std::get<0>(q) && (std::get<0>(p) == x0 || std::get<0>(p) == x1)) ||
        (std::get<1>(p) == std::get<1>(q) && (std::get<1>(p) == y0 || std::get<1>(p) == y1));
    if (!boundary && !edges.contains({q, p})) ++open;
  }
  CHECK(open == 0);
  CHECK(area == Approx((x1 - x0) * (y1 - y0)).epsilon(1e-12));
}

}  // namespace

TEST_CASE("every block's faces lie within its stated error of the grid", "[levels]") {
  const HeightField f = rough_field();
  const TerrainLevels l = build_terrain_levels(f, TerrainTones{}, 0.5);
  REQUIRE(l.tiles_east == 5);
  REQUIRE(l.tiles_north == 4);
  CHECK(l.coarsest[0] == 4);   // a whole tile
  CHECK(l.coarsest[4] == 0);   // 5 cells wide
  CHECK(l.coarsest[15] == 2);  // 16 × 4 cells
  // Errors are monotone: never below a quarter's.
  for (int t = 0; t < l.tiles(); ++t)
    for (int level = 1; level <= l.coarsest[static_cast<std::size_t>(t)]; ++level) {
      const Box box = box_of(f, l.tiles_east, t);
      for (int bj = 0; box.j0 + (bj << level) < box.j1; ++bj)
        for (int bi = 0; box.i0 + (bi << level) < box.i1; ++bi) {
          const double e = l.block_height_error(t, terrain_block_slot(level, bi, bj));
          if (level > 1)
            for (int q = 0; q < 4; ++q)
              CHECK(e >= l.block_height_error(
                             t, terrain_block_slot(level - 1, 2 * bi + q % 2, 2 * bj + q / 2)));
        }
    }
  int exact = 0, moved_blocks = 0, moved_points = 0;
  for (const TerrainSelection& selection : selections(l, 12)) {
    const std::vector<TerrainFace> faces = level_faces(f, l, selection);
    // Every face corner's height, by grid point.
    std::map<std::pair<int, int>, double> drawn;
    for (const TerrainFace& face : faces)
      for (const dvec3& c : face.corners) {
        const auto key = std::pair{static_cast<int>(std::lround((c.x - f.west) / f.spacing)),
                                   static_cast<int>(std::lround((c.y - f.south) / f.spacing))};
        const auto [it, fresh] = drawn.emplace(key, c.z);
        CHECK(it->second == c.z);  // one height per point
      }
    std::vector<TerrainBlock> all;
    for (int t = 0; t < l.tiles(); ++t)
      for (const TerrainBlock& b : drawn_blocks(f, l, selection, t)) all.push_back(b);
    // A corner moves only where it lies strictly inside a side of a drawn block, onto that
    // side: between the side's ends as drawn.
    for (const auto& [point, z] : drawn) {
      const auto [i, j] = point;
      int holders = 0;
      double expected = at(f, i, j);
      for (const TerrainBlock& b : all) {
        const int s = b.size;
        const bool on_row = (j == b.j0 || j == b.j0 + s) && i > b.i0 && i < b.i0 + s;
        const bool on_column = (i == b.i0 || i == b.i0 + s) && j > b.j0 && j < b.j0 + s;
        if (!on_row && !on_column) continue;
        ++holders;
        const double ha = on_row ? drawn.at({b.i0, j}) : drawn.at({i, b.j0});
        const double hb = on_row ? drawn.at({b.i0 + s, j}) : drawn.at({i, b.j0 + s});
        const double t =
            on_row ? (i - b.i0) / static_cast<double>(s) : (j - b.j0) / static_cast<double>(s);
        expected = ha + (hb - ha) * t;
      }
      CHECK(holders <= 1);
      CHECK(z == Approx(expected).margin(1e-9));
      moved_points += holders;
    }
    // Inside each drawn block the surface is within the block's error of the grid, plus the
    // largest move of its corners; exactly its error where no corner moved.
    for (int t = 0; t < l.tiles(); ++t)
      for (const TerrainBlock& b : drawn_blocks(f, l, selection, t)) {
        const int s = b.size;
        const double error = s > 1 ? l.block_height_error(t, terrain_block_slot(b)) : 0.0;
        double corner_move = 0.0;
        for (const auto& [i, j] :
             {std::pair{b.i0, b.j0}, {b.i0 + s, b.j0}, {b.i0, b.j0 + s}, {b.i0 + s, b.j0 + s}})
          corner_move = std::max(corner_move, std::abs(drawn.at({i, j}) - at(f, i, j)));
        double worst = 0.0;
        for (int j = b.j0; j <= b.j0 + s; ++j)
          for (int i = b.i0; i <= b.i0 + s; ++i) {
            const double x = f.west + i * f.spacing, y = f.south + j * f.spacing;
            bool found = false;
            for (const TerrainFace& face : faces) {
              if (face.tile != t || face.block.i0 != b.i0 || face.block.j0 != b.j0) continue;
              // A fan from the first corner (corners from smaller neighbours lie on the
              // edges).
              for (std::size_t k = 1; k + 1 < face.corners.size(); ++k) {
                double z = 0.0;
                if (!on_triangle(face.corners[0], face.corners[k], face.corners[k + 1], x, y, z))
                  continue;
                found = true;
                worst = std::max(worst, std::abs(at(f, i, j) - z));
                CHECK(std::abs(at(f, i, j) - z) <= error + corner_move + 1e-9);
              }
            }
            REQUIRE(found);
          }
        if (corner_move > 0.0) ++moved_blocks;
        if (corner_move == 0.0 && s > 1) {
          // The stated error is the largest (or a quarter's, kept monotone), not a loose
          // bound: float rounding only.
          double quarters = 0.0;
          if (s > 2)
            for (int q = 0; q < 4; ++q)
              quarters = std::max(
                  quarters,
                  l.block_height_error(
                      t, terrain_block_slot({b.i0 + q % 2 * s / 2, b.j0 + q / 2 * s / 2, s / 2})));
          CHECK(error <= std::max(worst, quarters) * (1 + 1e-6) + 1e-9);
          ++exact;
        }
      }
  }
  CHECK(exact > 400);
  CHECK(moved_blocks > 100);
  CHECK(moved_points > 400);
}

TEST_CASE("blocks of different sizes meet without a crack", "[levels]") {
  const HeightField f = rough_field();
  const TerrainLevels l = build_terrain_levels(f, TerrainTones{}, 0.5);
  const double east = f.west + (f.columns - 1) * f.spacing,
               north = f.south + (f.rows - 1) * f.spacing;
  std::mt19937 rng(11);
  std::vector<TerrainSelection> cases = selections(l, 20);
  for (int trial = 0; trial < 20; ++trial) {  // and every tile at one random level
    std::vector<std::uint8_t> levels(static_cast<std::size_t>(l.tiles()));
    for (auto& v : levels) v = static_cast<std::uint8_t>(rng() % 5);
    cases.push_back(uniform_selection(l, levels));
  }
  for (const TerrainSelection& selection : cases)
    check_closed(level_faces(f, l, selection), f.west, east, f.south, north);
}

TEST_CASE("a surround meets the grid's blocks without a crack", "[levels]") {
  // The rough grid with its edge made level, as a surround with levels needs.
  HeightField f = rough_field();
  for (int j = 0; j < f.rows; ++j)
    for (int i = 0; i < f.columns; ++i)
      if (i == 0 || j == 0 || i == f.columns - 1 || j == f.rows - 1)
        f.heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.columns) +
                  static_cast<std::size_t>(i)] = 4.0;
  TerrainLevels l = build_terrain_levels(f, TerrainTones{}, 0.5);
  l.surround = dvec2(2000.0, 1600.0);
  std::size_t surround_faces = 0;
  for (const TerrainSelection& selection : selections(l, 12)) {
    const std::vector<TerrainFace> faces = level_faces(f, l, selection);
    check_closed(faces, -1000.0, 1000.0, -800.0, 800.0);
    // Its faces are as many whatever the blocks (a frame's terrain keeps its objects).
    const auto n = static_cast<std::size_t>(std::count_if(
        faces.begin(), faces.end(), [](const TerrainFace& face) { return face.tile < 0; }));
    CHECK(n > 0);
    if (surround_faces == 0) surround_faces = n;
    CHECK(n == surround_faces);
  }
}

TEST_CASE("each tile draws the coarsest blocks whose error spans at most error_px", "[levels]") {
  Environment env;
  env.terrain = rough_field();
  const HeightField& f = env.terrain;
  auto levels = std::make_shared<TerrainLevels>(build_terrain_levels(f, TerrainTones{}, 0.5));
  env.levels = levels;
  const TerrainLevels& l = *levels;
  // How far on the screen, in elements, a point moves when raised by dz (both ends in
  // front of the sensor and inside the frame widened by an element; else -1).
  auto moved = [](const Camera& camera, const dvec3& p, double dz) {
    const dvec3 a = to_station(camera, p), b = to_station(camera, p + dvec3(0.0, 0.0, dz));
    if (a.x < camera.near || b.x < camera.near) return -1.0;
    const ScreenVertex pa = project(camera, a), pb = project(camera, b);
    for (const ScreenVertex& q : {pa, pb})
      if (q.x < -1.0 || q.x > camera.width + 1.0 || q.y < -1.0 || q.y > camera.height + 1.0)
        return -1.0;
    return std::hypot(pb.x - pa.x, pb.y - pa.y);
  };
  // A block's box: its extent, with its tile's grid heights.
  std::vector<double> tile_lo, tile_hi;
  for (int t = 0; t < l.tiles(); ++t) {
    const Box b = box_of(f, l.tiles_east, t);
    double lo = 1e300, hi = -1e300;
    for (int j = b.j0; j <= b.j1; ++j)
      for (int i = b.i0; i <= b.i1; ++i)
        lo = std::min(lo, at(f, i, j)), hi = std::max(hi, at(f, i, j));
    tile_lo.push_back(lo), tile_hi.push_back(hi);
  }
  auto corners_of = [&](int t, int i0, int j0, int s) {
    const dvec3 lo(f.west + i0 * f.spacing, f.south + j0 * f.spacing,
                   tile_lo[static_cast<std::size_t>(t)]);
    const dvec3 hi(f.west + std::min(i0 + s, f.columns - 1) * f.spacing,
                   f.south + std::min(j0 + s, f.rows - 1) * f.spacing,
                   tile_hi[static_cast<std::size_t>(t)]);
    return std::pair{lo, hi};
  };
  // Sensors along an approach from 40 km out (the noise's 2–3 m error per level spans
  // half an element only from about 5 km), at three heights, looking at the grid, level
  // and rolled 40° (so that heights also move across the screen).
  int finer = 0, coarser = 0, levels_seen[5] = {}, near_tight = 0;
  double worst = 0.0;
  for (int step = 0; step < 40; ++step)
    for (const double up : {20.0, 300.0, 2000.0})
      for (const double roll : {0.0, 40.0}) {
        const double out = 40000.0 * std::pow(0.93, step);
        const double down = std::atan2(up, out) * 180.0 / 3.14159265358979;
        Camera camera = camera_at({-out * 0.5, -out * 0.866, up}, 30.0, down);
        const double r = roll * 3.14159265358979 / 180.0;
        const dvec3 v = camera.axes[1], w = camera.axes[2];
        camera.axes[1] = std::cos(r) * v - std::sin(r) * w;
        camera.axes[2] = std::sin(r) * v + std::cos(r) * w;
        const TerrainSelection chosen = select_terrain_blocks(env, camera);
        REQUIRE(chosen.size() == static_cast<std::size_t>(l.tiles()));
        for (int t = 0; t < l.tiles(); ++t) {
          const int coarsest = l.coarsest[static_cast<std::size_t>(t)];
          for (const TerrainBlock& b : drawn_blocks(f, l, chosen, t)) {
            const int level = level_of(b.size);
            ++levels_seen[level];
            const auto [blo, bhi] = corners_of(t, b.i0, b.j0, b.size);
            if (level < coarsest) {
              // Its parent was split: in view, and its error would move a corner of its box
              // by more than two thirds of error_px (the bound is not loose by more than its
              // directions and depths allow).
              const int ps = 2 * b.size;
              const int pi = b.i0 / ps * ps, pj = b.j0 / ps * ps;
              const auto [plo, phi] = corners_of(t, pi, pj, ps);
              CHECK_FALSE(box_outside(camera, plo, phi));
              const double error = l.block_height_error(
                  t, terrain_block_slot(level + 1, pi % 16 / ps, pj % 16 / ps));
              double most = -1.0;
              for (int c = 0; c < 8; ++c)
                for (const double dz : {error, -error})
                  most = std::max(most, moved(camera,
                                              {c & 1 ? phi.x : plo.x, c & 2 ? phi.y : plo.y,
                                               c & 4 ? phi.z : plo.z},
                                              dz));
              if (most >= 0.0) {
                CHECK(most > 0.5 / 1.5);
                ++near_tight;
              }
              ++finer;
            } else {
              ++coarser;
            }
            // Its grid points and box corners, raised and lowered by its error, move by at
            // most error_px on the screen (a block out of view is not asked).
            if (level == 0 || box_outside(camera, blo, bhi)) continue;
            const double error = l.block_height_error(t, terrain_block_slot(b));
            std::vector<dvec3> points;
            for (int j = b.j0; j <= b.j0 + b.size; ++j)
              for (int i = b.i0; i <= b.i0 + b.size; ++i)
                points.emplace_back(f.west + i * f.spacing, f.south + j * f.spacing, at(f, i, j));
            for (int c = 0; c < 8; ++c)
              points.emplace_back(c & 1 ? bhi.x : blo.x, c & 2 ? bhi.y : blo.y,
                                  c & 4 ? bhi.z : blo.z);
            for (const dvec3& p : points)
              for (const double dz : {error, -error}) worst = std::max(worst, moved(camera, p, dz));
          }
        }
      }
  CHECK(worst <= 0.5 * (1 + 1e-9));
  CHECK(worst > 0.25);  // (the blocks use most of what error_px allows)
  CHECK(near_tight > 50);
  CHECK(finer > 100);  // near blocks are finer than their tile's coarsest
  CHECK(coarser > 100);
  for (const int seen : levels_seen) CHECK(seen > 20);
  // From farther back along the same sight line, no block the nearer sensor sees is drawn
  // finer.
  const Camera camera = camera_at({-300.0, -400.0, 60.0}, 30.0, 10.0);
  const TerrainSelection chosen = select_terrain_blocks(env, camera);
  const Camera back = camera_at(camera.position - 2000.0 * camera.axes[0], 30.0, 10.0);
  const TerrainSelection far = select_terrain_blocks(env, back);
  int compared = 0, split_in_view = 0;
  for (int t = 0; t < l.tiles(); ++t) {
    // Blocks beside and behind this sensor are out of view: only blocks in view are split.
    for (const TerrainBlock& b : drawn_blocks(f, l, chosen, t)) {
      if (level_of(b.size) == l.coarsest[static_cast<std::size_t>(t)]) continue;
      const int ps = 2 * b.size;
      const auto [plo, phi] = corners_of(t, b.i0 / ps * ps, b.j0 / ps * ps, ps);
      CHECK_FALSE(box_outside(camera, plo, phi));
      ++split_in_view;
    }
    const std::vector<TerrainBlock> from_far = drawn_blocks(f, l, far, t);
    for (const TerrainBlock& b : drawn_blocks(f, l, chosen, t)) {
      const auto [blo, bhi] = corners_of(t, b.i0, b.j0, b.size);
      if (b.size == 16 || box_outside(camera, blo, bhi)) continue;
      for (const TerrainBlock& c : from_far)
        if (c.i0 >= b.i0 && c.i0 < b.i0 + b.size && c.j0 >= b.j0 && c.j0 < b.j0 + b.size) {
          CHECK(c.size >= b.size);
          ++compared;
        }
    }
  }
  CHECK(compared > 100);
  CHECK(split_in_view > 100);
}

TEST_CASE("a frame's terrain depends on its viewpoint alone", "[levels]") {
  const std::filesystem::path dir = test::scratch_dir("levels");
  const HeightField f = rough_field();
  {
    std::ofstream grid(dir / "ground.asc");
    grid.precision(17);
    grid << "ncols " << f.columns << "\nnrows " << f.rows << "\nxllcenter " << f.west
         << "\nyllcenter " << f.south << "\ncellsize " << f.spacing << "\n";
    for (int j = f.rows - 1; j >= 0; --j) {
      for (int i = 0; i < f.columns; ++i) grid << (i ? " " : "") << at(f, i, j);
      grid << "\n";
    }
    std::ofstream scene(dir / "scene.toml");
    scene
        << "[scene]\nname = \"levels\"\norigin = { lat = 30.0, lon = -86.0, height = 5.0 }\n"
           "[terrain]\ngrid = \"ground.asc\"\nerror_px = 0.5\n"
           "tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }\n"
           "[[object]]\nmodel = \"box_building\"\nname = \"hall\"\nat = { east = 0.0, north = 0.0 "
           "}\n"
           "size = { length = 30.0, width = 20.0, height = 12.0 }\n"
           "tones.roof = { day_bright = 200, day_dark = 150, night_bright = 60, night_dark = 50 }\n"
           "tones.walls = { day_bright = 180, day_dark = 120, night_bright = 60, night_dark = 50 "
           "}\n";
  }
  const Environment base = compile_scene(dir / "scene.toml");
  REQUIRE(base.levels);
  // The terrain is compiled after the hall: its objects are the last ones.
  CHECK(base.objects.front().name == "hall");
  CHECK(base.levels->first_object == 1);
  const Camera near = camera_at({-300.0, -400.0, 40.0}, 30.0, 8.0);
  const Camera other = camera_at({200.0, -300.0, 80.0}, -20.0, 15.0);
  FrameEnvironment fresh(base), used(base);
  const Environment& a = fresh.at(near);
  used.at(other);
  const Environment& b = used.at(near);
  CHECK(fresh.levels() != uniform_selection(*base.levels, base.levels->coarsest));
  REQUIRE(a.faces.size() == b.faces.size());
  REQUIRE(a.vertices.size() == b.vertices.size());
  CHECK(a.vertices == b.vertices);
  for (std::size_t k = 0; k < a.faces.size(); ++k) {
    CHECK(a.faces[k].vertices == b.faces[k].vertices);
    CHECK(a.faces[k].object == b.faces[k].object);
  }
  // The objects keep their indices and names; each face belongs to its object's range.
  REQUIRE(a.objects.size() == base.objects.size());
  REQUIRE(a.clusters.size() == a.objects.size());
  Environment check = a;  // bounds, centroids and clusters as the compiler makes them
  for (std::uint32_t o = 0; o < a.objects.size(); ++o) {
    finish_object(check, o);
    CHECK(a.objects[o].bounds_min == check.objects[o].bounds_min);
    CHECK(a.objects[o].bounds_max == check.objects[o].bounds_max);
    CHECK(a.objects[o].centroid == check.objects[o].centroid);
    const Cluster expected = object_cluster(a, o);
    CHECK(a.clusters[o].corners == expected.corners);
    CHECK(a.clusters[o].centroid == expected.centroid);
    CHECK(a.clusters[o].bounds_min == expected.bounds_min);
    CHECK(a.clusters[o].bounds_max == expected.bounds_max);
    CHECK(a.objects[o].name == base.objects[o].name);
    CHECK(a.objects[o].cluster == o);
    for (std::uint32_t k = 0; k < a.objects[o].face_count; ++k)
      CHECK(a.faces[a.objects[o].first_face + k].object == o);
  }
  CHECK(a.faces.size() > base.faces.size());  // finer near the sensor
  // The hall is unchanged.
  CHECK(a.objects[0].first_face == base.objects[0].first_face);
  CHECK(a.objects[0].face_count == base.objects[0].face_count);

  // The ground truth of a frame drawn from its own terrain: the legend is the scene's,
  // the faces the frame's (more of them than the scene has).
  FrameSpec spec;
  spec.camera = near;
  ToneCache cache(a);
  std::vector<double> coverage;
  const ToneFrame frame = frames_one_to_three(a, spec, cache, coverage);
  const TruthLegend legend = make_legend(base);
  const FrameTruth truth =
      frame_truth(a, legend, spec.camera, frame.face, frame.depth, coverage, 4.0);
  const Image<std::uint32_t> object_ids = truth.ids.object_image(),
                             class_ids = truth.ids.category_image();
  int beyond = 0, hall = 0;
  for (std::size_t i = 0; i < frame.face.size(); ++i) {
    const unsigned id = frame.face.pixels[i];
    if (id == no_face) continue;
    beyond += id >= base.faces.size() ? 1 : 0;
    const Object& object = a.objects[a.faces[id].object];
    hall += object.name == "hall" ? 1 : 0;
    REQUIRE(object_ids.pixels[i] == legend.id_of_part[a.faces[id].object]);
    CHECK(legend.classes[class_ids.pixels[i] - 1] ==
          (object.layer == Layer::terrain ? "terrain" : "building"));
  }
  CHECK(beyond > 0);
  CHECK(hall > 0);
}

TEST_CASE("terrain levels reject what they cannot do, at the key", "[levels]") {
  const std::filesystem::path dir = test::scratch_dir("levels-bad");
  {
    std::ofstream grid(dir / "ground.asc");
    grid << "ncols 3\nnrows 3\nxllcenter 0\nyllcenter 0\ncellsize 10\n0 1 2\n1 2 3\n2 3 4\n";
  }
  auto compile = [&](const std::string& extra) {
    std::ofstream scene(dir / "scene.toml");
    scene << "[scene]\nname = \"bad\"\norigin = { lat = 30.0, lon = -86.0, height = 5.0 }\n"
             "[terrain]\ngrid = \"ground.asc\"\n"
             "tones = { day_bright = 120, day_dark = 90, night_bright = 70, night_dark = 60 }\n"
          << extra;
    scene.close();
    return compile_scene(dir / "scene.toml");
  };
  CHECK_THROWS_WITH(compile("error_px = 0.5\ntolerance = 0.1\n"),
                    Catch::Contains("scene.toml:8:") && Catch::Contains("terrain.tolerance"));
  CHECK_THROWS_WITH(compile("error_px = 0.0\n"), Catch::Contains("error_px"));
  CHECK_THROWS_WITH(compile("error_px = 0.5\nsize = { east = 1000.0, north = 1000.0 }\n"),
                    Catch::Contains("size") && Catch::Contains("level grid edge"));
  CHECK_NOTHROW(compile("error_px = 0.5\n"));
}
