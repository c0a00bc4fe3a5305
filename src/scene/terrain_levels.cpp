#include "scene/terrain_levels.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>

#include "scene/priority.hpp"
#include "scene/solid_builder.hpp"

namespace aeoss {

namespace {

/// A tile's cells: [i0, i1] × [j0, j1] in grid points.
struct TileBox {
  int i0, j0, i1, j1;
};

TileBox tile_box(const HeightField& f, const TerrainLevels& l, int tile) {
  const int ti = tile % l.tiles_east, tj = tile / l.tiles_east;
  const int i0 = ti * terrain_tile_cells, j0 = tj * terrain_tile_cells;
  return {i0, j0, std::min(i0 + terrain_tile_cells, f.columns - 1),
          std::min(j0 + terrain_tile_cells, f.rows - 1)};
}

double grid_height(const HeightField& f, int i, int j) {
  return f.heights[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.columns) +
                   static_cast<std::size_t>(i)];
}

/// The height at `pos` along a line of grid points sampled every `step` from `start`:
/// the grid's own where `pos` is a sample, else interpolated between the two samples
/// around it. `at(k)` is the grid height at position k along the line. Both tiles of a
/// shared side call this with the same arguments, so they get the same bits.
template <class At>
double along(int pos, int start, int step, At at) {
  const int a = start + (pos - start) / step * step;
  if (a == pos) return at(pos);
  const double t = static_cast<double>(pos - a) / step;
  const double ha = at(a), hb = at(a + step);
  return ha + (hb - ha) * t;
}

/// The height of level `level`'s surface of tile `tile` at grid point (i, j) in the
/// tile, without any neighbour's adjustment.
double level_height(const HeightField& f, const TerrainLevels& l, int tile, int level, int i,
                    int j) {
  const TileBox b = tile_box(f, l, tile);
  const int s = 1 << level;
  const int ci = std::min(b.i0 + (i - b.i0) / s * s, b.i1 - s);
  const int cj = std::min(b.j0 + (j - b.j0) / s * s, b.j1 - s);
  const double u = static_cast<double>(i - ci) / s, v = static_cast<double>(j - cj) / s;
  const double sw = grid_height(f, ci, cj), se = grid_height(f, ci + s, cj),
               ne = grid_height(f, ci + s, cj + s), nw = grid_height(f, ci, cj + s);
  if (u >= v) return sw + u * (se - sw) + v * (ne - se);  // the south-east triangle
  return sw + u * (ne - nw) + v * (nw - sw);
}

}  // namespace

TerrainLevels build_terrain_levels(const HeightField& f, const TerrainTones& tones,
                                   double error_px) {
  if (!(error_px > 0.0)) throw std::invalid_argument("terrain error_px must be > 0");
  if (f.columns < 2 || f.rows < 2)
    throw std::invalid_argument("terrain levels need a grid of at least 2 x 2 points");
  TerrainLevels l;
  l.error_px = error_px;
  l.tones = tones;
  l.tiles_east = (f.columns - 1 + terrain_tile_cells - 1) / terrain_tile_cells;
  l.tiles_north = (f.rows - 1 + terrain_tile_cells - 1) / terrain_tile_cells;
  const auto n = static_cast<std::size_t>(l.tiles());
  l.coarsest.assign(n, 0);
  l.low.assign(n, 0.0f);
  l.high.assign(n, 0.0f);
  l.error.assign(n * 5, 0.0f);
  for (int t = 0; t < l.tiles(); ++t) {
    const TileBox b = tile_box(f, l, t);
    int coarsest = 0;
    while (coarsest < terrain_coarsest_level && (b.i1 - b.i0) % (2 << coarsest) == 0 &&
           (b.j1 - b.j0) % (2 << coarsest) == 0)
      ++coarsest;
    l.coarsest[static_cast<std::size_t>(t)] = static_cast<std::uint8_t>(coarsest);
    double lo = 1e300, hi = -1e300;
    for (int j = b.j0; j <= b.j1; ++j)
      for (int i = b.i0; i <= b.i1; ++i) {
        lo = std::min(lo, grid_height(f, i, j));
        hi = std::max(hi, grid_height(f, i, j));
      }
    // Rounded outward, so that the float bounds still hold every height.
    l.low[static_cast<std::size_t>(t)] = std::nextafter(static_cast<float>(lo), -1e30f);
    l.high[static_cast<std::size_t>(t)] = std::nextafter(static_cast<float>(hi), 1e30f);
    double worst = 0.0;
    for (int level = 1; level <= terrain_coarsest_level; ++level) {
      if (level <= coarsest)
        for (int j = b.j0; j <= b.j1; ++j)
          for (int i = b.i0; i <= b.i1; ++i)
            worst = std::max(worst,
                             std::abs(grid_height(f, i, j) - level_height(f, l, t, level, i, j)));
      // Rounded up: the stored error never understates the computed one.
      l.error[static_cast<std::size_t>(t) * 5 + static_cast<std::size_t>(level)] =
          std::nextafter(static_cast<float>(worst), 1e30f);
    }
  }
  return l;
}

void for_each_level_face(const HeightField& f, const TerrainLevels& l,
                         const std::vector<std::uint8_t>& tile_levels,
                         const std::function<void(TerrainFace&)>& emit) {
  if (tile_levels.size() != static_cast<std::size_t>(l.tiles()))
    throw std::invalid_argument("level_faces: one level per tile");
  auto step_of = [&](int ti, int tj) {
    return 1 << std::min(tile_levels[static_cast<std::size_t>(tj * l.tiles_east + ti)],
                         l.coarsest[static_cast<std::size_t>(tj * l.tiles_east + ti)]);
  };
  // Faces on the grid's edge, for the surround's corners.
  std::vector<TerrainFace> edge;
  TerrainFace face;
  std::vector<dvec3> lower, upper;  // a square's two triangles, kept across squares
  const TerrainTones& tt = l.tones;
  const double steep_cos = std::cos(tt.steep_slope * degrees);
  const int cell_columns = f.columns - 1;
  auto cell_class = [&](int i, int j) {
    return tt.cell_class.empty() ? 0
                                 : tt.cell_class[static_cast<std::size_t>(j) *
                                                     static_cast<std::size_t>(cell_columns) +
                                                 static_cast<std::size_t>(i)];
  };
  for (int t = 0; t < l.tiles(); ++t) {
    const TileBox b = tile_box(f, l, t);
    const int ti = t % l.tiles_east, tj = t / l.tiles_east;
    const int s = step_of(ti, tj);
    // The step of each side: the coarser of this tile's and its neighbour's (the grid's
    // edge has no neighbour).
    const int south = tj > 0 ? std::max(s, step_of(ti, tj - 1)) : s;
    const int north = tj + 1 < l.tiles_north ? std::max(s, step_of(ti, tj + 1)) : s;
    const int west = ti > 0 ? std::max(s, step_of(ti - 1, tj)) : s;
    const int east = ti + 1 < l.tiles_east ? std::max(s, step_of(ti + 1, tj)) : s;
    // The finer neighbour's step where it is finer (its vertices become our corners).
    const int south_fine = tj > 0 ? std::min(s, step_of(ti, tj - 1)) : s;
    const int north_fine = tj + 1 < l.tiles_north ? std::min(s, step_of(ti, tj + 1)) : s;
    const int west_fine = ti > 0 ? std::min(s, step_of(ti - 1, tj)) : s;
    const int east_fine = ti + 1 < l.tiles_east ? std::min(s, step_of(ti + 1, tj)) : s;
    auto x = [&](int i) { return f.west + i * f.spacing; };
    auto y = [&](int j) { return f.south + j * f.spacing; };
    auto row = [&](int j) { return [&f, j](int i) { return grid_height(f, i, j); }; };
    auto column = [&](int i) { return [&f, i](int j) { return grid_height(f, i, j); }; };
    // A vertex of this tile at its own step: on a side toward a coarser tile, on that
    // tile's edge.
    auto point = [&](int i, int j) {
      double z = grid_height(f, i, j);
      if (j == b.j0 && south > s) z = along(i, b.i0, south, row(j));
      if (j == b.j1 && north > s) z = along(i, b.i0, north, row(j));
      if (i == b.i0 && west > s) z = along(j, b.j0, west, column(i));
      if (i == b.i1 && east > s) z = along(j, b.j0, east, column(i));
      return dvec3(x(i), y(j), z);
    };
    for (int cj = b.j0; cj < b.j1; cj += s)
      for (int ci = b.i0; ci < b.i1; ci += s) {
        const dvec3 sw = point(ci, cj), se = point(ci + s, cj), ne = point(ci + s, cj + s),
                    nw = point(ci, cj + s);
        lower.assign({sw});
        if (cj == b.j0 && south_fine < s)
          for (int i = ci + south_fine; i < ci + s; i += south_fine)
            lower.emplace_back(x(i), y(cj), along(i, b.i0, s, row(cj)));
        lower.push_back(se);
        if (ci + s == b.i1 && east_fine < s)
          for (int j = cj + east_fine; j < cj + s; j += east_fine)
            lower.emplace_back(x(ci + s), y(j), along(j, b.j0, s, column(ci + s)));
        lower.push_back(ne);
        upper.assign({sw, ne});
        if (cj + s == b.j1 && north_fine < s)
          for (int i = ci + s - north_fine; i > ci; i -= north_fine)
            upper.emplace_back(x(i), y(cj + s), along(i, b.i0, s, row(cj + s)));
        upper.push_back(nw);
        if (ci == b.i0 && west_fine < s)
          for (int j = cj + s - west_fine; j > cj; j -= west_fine)
            upper.emplace_back(x(ci), y(j), along(j, b.j0, s, column(ci)));
        const FourTones lower_tones =
            terrain_tones_for(tt, steep_cos, cell_class(ci + 2 * s / 3, cj + s / 3), sw, se, ne,
                              (sw.z + se.z + ne.z) / 3.0);
        const FourTones upper_tones =
            terrain_tones_for(tt, steep_cos, cell_class(ci + s / 3, cj + 2 * s / 3), sw, ne, nw,
                              (sw.z + ne.z + nw.z) / 3.0);
        const bool on_edge = cj == 0 || ci == 0 || cj + s == f.rows - 1 || ci + s == f.columns - 1;
        for (const bool is_lower : {true, false}) {
          const std::vector<dvec3>& corners = is_lower ? lower : upper;
          face.corners.assign(corners.begin(), corners.end());
          face.tones = is_lower ? lower_tones : upper_tones;
          face.tile = t;
          face.block = {ci, cj, s,
                        is_lower ? TerrainBlock::Part::lower : TerrainBlock::Part::upper};
          if (l.surround && on_edge) edge.push_back(face);
          emit(face);
        }
      }
  }
  if (l.surround) {
    const std::size_t grid_faces = edge.size();
    std::string why;
    if (!add_surround(f, l.surround->x, l.surround->y, l.surround_tones, edge, why))
      throw std::invalid_argument(why);
    for (std::size_t k = grid_faces; k < edge.size(); ++k) emit(edge[k]);
  }
}

std::vector<TerrainFace> level_faces(const HeightField& f, const TerrainLevels& l,
                                     const std::vector<std::uint8_t>& tile_levels) {
  std::vector<TerrainFace> faces;
  for_each_level_face(f, l, tile_levels, [&](TerrainFace& face) { faces.push_back(face); });
  return faces;
}

void replace_terrain_faces(Environment& env, const std::vector<std::uint8_t>& tile_levels) {
  if (!env.levels) throw std::logic_error("replace_terrain_faces: the terrain has no levels");
  const TerrainLevels& l = *env.levels;
  const HeightField& f = env.terrain;
  const auto tiles = static_cast<std::uint32_t>(l.tiles());
  if (env.tiles.size() != tiles)
    throw std::logic_error("replace_terrain_faces: one terrain object per tile");
  // The faces are written over the previous frame's, keeping their lists' storage.
  env.vertices.resize(l.first_vertex);
  std::size_t next_face = l.first_face;
  // Each tile's corners are grid points (a tile has one corner per grid point), so they
  // are shared by their place in the tile; the surround's faces share within each face.
  constexpr int side = terrain_tile_cells + 1;
  std::vector<std::uint32_t> slot(side * side);
  std::uint32_t object = l.first_object;
  std::uint32_t object_vertex = l.first_vertex;
  int current = -2;
  auto close = [&] {
    if (current == -2) return;
    // As finish_object and object_cluster: the object's distinct vertices are those
    // added since it began.
    Object& o = env.objects[object];
    Cluster& c = env.clusters[object];
    c.corners.resize(env.vertices.size() - object_vertex);
    std::iota(c.corners.begin(), c.corners.end(), object_vertex);
    bound_object(o, env.vertices, c.corners);
    lowest_first(env, c.corners);
    c.centroid = o.centroid;
    c.bounds_min = o.bounds_min;
    c.bounds_max = o.bounds_max;
    ++object;
  };
  for_each_level_face(f, l, tile_levels, [&](TerrainFace& face) {
    if (face.tile != current || face.tile < 0) {
      close();
      if (object >= env.objects.size())
        throw std::logic_error("replace_terrain_faces: the terrain's object count changed");
      current = face.tile;
      object_vertex = static_cast<std::uint32_t>(env.vertices.size());
      env.objects[object].first_face = static_cast<std::uint32_t>(next_face);
      env.objects[object].face_count = 0;
      if (face.tile >= 0) env.tiles[static_cast<std::size_t>(face.tile)].blocks.clear();
      std::fill(slot.begin(), slot.end(), ~0u);
    }
    Face& out = next_face < env.faces.size() ? env.faces[next_face] : env.faces.emplace_back();
    ++next_face;
    out.vertices.clear();
    out.vertex_normals.clear();
    // As SolidBuilder::add_face: Newell's normal, the plane through the corners' mean.
    dvec3 n(0.0), centre(0.0);
    const std::size_t count = face.corners.size();
    for (std::size_t k = 0; k < count; ++k) {
      const dvec3& a = face.corners[k];
      const dvec3& b = face.corners[(k + 1) % count];
      n += dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
      centre += a;
    }
    out.normal = n / glm::length(n);
    out.offset = glm::dot(out.normal, centre / static_cast<double>(count));
    out.tones = face.tones;
    out.object = object;
    for (const dvec3& c : face.corners) {
      std::uint32_t* shared = nullptr;
      if (face.tile >= 0) {
        const int i = static_cast<int>(std::lround((c.x - f.west) / f.spacing)) -
                      face.tile % l.tiles_east * terrain_tile_cells;
        const int j = static_cast<int>(std::lround((c.y - f.south) / f.spacing)) -
                      face.tile / l.tiles_east * terrain_tile_cells;
        shared = &slot[static_cast<std::size_t>(j * side + i)];
      }
      if (!shared || *shared == ~0u) {
        if (shared) *shared = static_cast<std::uint32_t>(env.vertices.size());
        out.vertices.push_back(static_cast<std::uint32_t>(env.vertices.size()));
        env.vertices.push_back(c);
      } else {
        out.vertices.push_back(*shared);
      }
    }
    ++env.objects[object].face_count;
    if (face.tile >= 0) env.tiles[static_cast<std::size_t>(face.tile)].blocks.push_back(face.block);
  });
  close();
  env.faces.resize(next_face);
  if (object != env.objects.size())
    throw std::logic_error("replace_terrain_faces: the terrain's object count changed");
}

std::uint32_t append_terrain_objects(Environment& env, std::vector<TerrainFace> faces,
                                     const SourceLocation& where) {
  // One object per grid tile, its faces in the order of their blocks; the surround's
  // faces one object each.
  std::stable_sort(faces.begin(), faces.end(), [](const TerrainFace& a, const TerrainFace& b) {
    return static_cast<unsigned>(a.tile) < static_cast<unsigned>(b.tile);
  });
  const auto first = static_cast<std::uint32_t>(env.objects.size());
  SolidBuilder out(env, "terrain", Layer::terrain, where, "terrain");
  std::vector<TerrainTile> tiles;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const TerrainFace& face = faces[k];
    const bool new_part = k > 0 && (face.tile != faces[k - 1].tile || face.tile < 0);
    if (new_part) out.begin_part();
    if (face.tile >= 0) {
      if (tiles.empty() || new_part || k == 0) tiles.emplace_back();
      tiles.back().blocks.push_back(face.block);
    }
    out.add_face(face.corners, face.tones);
  }
  const std::vector<std::uint32_t> parts = out.finish();
  for (std::size_t t = 0; t < tiles.size(); ++t) tiles[t].object = parts[t];
  env.tiles = std::move(tiles);
  return first;
}

std::size_t append_terrain_levels(Environment& env, std::shared_ptr<TerrainLevels> levels,
                                  const SourceLocation& where) {
  levels->first_vertex = static_cast<std::uint32_t>(env.vertices.size());
  levels->first_face = static_cast<std::uint32_t>(env.faces.size());
  std::vector<TerrainFace> faces = level_faces(env.terrain, *levels, levels->coarsest);
  const std::size_t count = faces.size();
  levels->first_object = append_terrain_objects(env, std::move(faces), where);
  env.levels = std::move(levels);
  return count;
}

}  // namespace aeoss
