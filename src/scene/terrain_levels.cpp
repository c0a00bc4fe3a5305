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

/// The largest vertical distance from a grid point of block (ci, cj) of s cells (its
/// edges included) to the block's two triangles.
double block_distance(const HeightField& f, int ci, int cj, int s) {
  const double sw = grid_height(f, ci, cj), se = grid_height(f, ci + s, cj),
               ne = grid_height(f, ci + s, cj + s), nw = grid_height(f, ci, cj + s);
  double worst = 0.0;
  for (int j = cj; j <= cj + s; ++j)
    for (int i = ci; i <= ci + s; ++i) {
      const double u = static_cast<double>(i - ci) / s, v = static_cast<double>(j - cj) / s;
      const double z = u >= v ? sw + u * (se - sw) + v * (ne - se)   // the south-east triangle
                              : sw + u * (ne - nw) + v * (nw - sw);  // the north-west one
      worst = std::max(worst, std::abs(grid_height(f, i, j) - z));
    }
  return worst;
}

/// The blocks a selection draws (each as its south-west cell and size, Part::square),
/// and the heights their corners take.
class DrawnBlocks {
 public:
  DrawnBlocks(const HeightField& f, const TerrainLevels& l, const TerrainSelection& selection)
      : f_(f), l_(l), selection_(selection) {}

  /// The drawn block holding cell (i, j) of the grid.
  [[nodiscard]] TerrainBlock at(int i, int j) const {
    const int ti = i / terrain_tile_cells, tj = j / terrain_tile_cells;
    const auto t = static_cast<std::size_t>(tj * l_.tiles_east + ti);
    const int i0 = ti * terrain_tile_cells, j0 = tj * terrain_tile_cells;
    const int root = 1 << l_.coarsest[t];
    TerrainBlock b{i0 + (i - i0) / root * root, j0 + (j - j0) / root * root, root};
    while (b.size > 1 && selection_[t].split(terrain_block_slot(b))) {
      b.size /= 2;
      if (i >= b.i0 + b.size) b.i0 += b.size;
      if (j >= b.j0 + b.size) b.j0 += b.size;
    }
    return b;
  }

  /// The height of grid point (i, j) as drawn: strictly inside a side of a drawn block
  /// (at most one holds it so, and it is larger than every block with a corner there),
  /// interpolated along that side between its ends as drawn; else the grid's. Every
  /// block calls this for the same point with the same arguments: the same bits.
  [[nodiscard]] double height(int i, int j) const {
    // Strictly inside a side of s cells, a point is off the multiples of s along it:
    // tile corners (multiples of 16 both ways) are on no side.
    if (i % terrain_tile_cells == 0 && j % terrain_tile_cells == 0) return grid_height(f_, i, j);
    for (const auto& [di, dj] : {std::pair{-1, -1}, {0, -1}, {-1, 0}, {0, 0}}) {
      const int ci = i + di, cj = j + dj;
      if (ci < 0 || cj < 0 || ci >= f_.columns - 1 || cj >= f_.rows - 1) continue;
      const TerrainBlock b = at(ci, cj);
      const int s = b.size;
      if ((j == b.j0 || j == b.j0 + s) && i > b.i0 && i < b.i0 + s)
        return between(height(b.i0, j), height(b.i0 + s, j), i - b.i0, s);
      if ((i == b.i0 || i == b.i0 + s) && j > b.j0 && j < b.j0 + s)
        return between(height(i, b.j0), height(i, b.j0 + s), j - b.j0, s);
    }
    return grid_height(f_, i, j);
  }

  /// Tile t's drawn blocks, south row first, then west to east.
  void of_tile(int t, std::vector<TerrainBlock>& out) const {
    out.clear();
    const TileBox b = tile_box(f_, l_, t);
    const int s = 1 << l_.coarsest[static_cast<std::size_t>(t)];
    for (int cj = b.j0; cj < b.j1; cj += s)
      for (int ci = b.i0; ci < b.i1; ci += s) descend(t, {ci, cj, s}, out);
    std::sort(out.begin(), out.end(), [](const TerrainBlock& x, const TerrainBlock& y) {
      return x.j0 != y.j0 ? x.j0 < y.j0 : x.i0 < y.i0;
    });
  }

 private:
  /// The height at `k` of `s` steps from a side's end at height ha to its other at hb.
  static double between(double ha, double hb, int k, int s) {
    const double t = static_cast<double>(k) / s;
    return ha + (hb - ha) * t;
  }

  void descend(int t, const TerrainBlock& b, std::vector<TerrainBlock>& out) const {
    if (b.size == 1 || !selection_[static_cast<std::size_t>(t)].split(terrain_block_slot(b))) {
      out.push_back(b);
      return;
    }
    const int half = b.size / 2;
    for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}})
      descend(t, {b.i0 + di * half, b.j0 + dj * half, half}, out);
  }

  const HeightField& f_;
  const TerrainLevels& l_;
  const TerrainSelection& selection_;
};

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
  l.block_error.assign(n * terrain_tile_blocks, 0.0f);
  std::vector<double> worst(terrain_tile_blocks);  // per block, before rounding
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
    // Each block's error, finest first so that a block's quarters are known before it
    // (monotone: never below a quarter's).
    for (int level = 1; level <= coarsest; ++level) {
      const int s = 1 << level;
      for (int bj = 0; b.j0 + bj * s < b.j1; ++bj)
        for (int bi = 0; b.i0 + bi * s < b.i1; ++bi) {
          double e = block_distance(f, b.i0 + bi * s, b.j0 + bj * s, s);
          if (level > 1)
            for (const auto& [qi, qj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}})
              e = std::max(e, worst[static_cast<std::size_t>(
                                  terrain_block_slot(level - 1, 2 * bi + qi, 2 * bj + qj))]);
          const int slot = terrain_block_slot(level, bi, bj);
          worst[static_cast<std::size_t>(slot)] = e;
          // Rounded up: the stored error never understates the computed one.
          l.block_error[static_cast<std::size_t>(t) * terrain_tile_blocks +
                        static_cast<std::size_t>(slot)] =
              std::nextafter(static_cast<float>(e), 1e30f);
        }
    }
  }
  return l;
}

TerrainSelection uniform_selection(const TerrainLevels& l,
                                   const std::vector<std::uint8_t>& tile_levels) {
  if (tile_levels.size() != static_cast<std::size_t>(l.tiles()))
    throw std::invalid_argument("uniform_selection: one level per tile");
  TerrainSelection out(tile_levels.size());
  for (std::size_t t = 0; t < out.size(); ++t)
    for (int level = std::min<int>(tile_levels[t], l.coarsest[t]) + 1; level <= l.coarsest[t];
         ++level)
      for (int bj = 0; bj < terrain_tile_cells >> level; ++bj)
        for (int bi = 0; bi < terrain_tile_cells >> level; ++bi)
          out[t].set(terrain_block_slot(level, bi, bj));
  return out;
}

std::vector<TerrainBlock> drawn_blocks(const HeightField& f, const TerrainLevels& l,
                                       const TerrainSelection& selection, int tile) {
  if (selection.size() != static_cast<std::size_t>(l.tiles()))
    throw std::invalid_argument("drawn_blocks: one split mask per tile");
  std::vector<TerrainBlock> blocks;
  DrawnBlocks(f, l, selection).of_tile(tile, blocks);
  return blocks;
}

void for_each_level_face(const HeightField& f, const TerrainLevels& l,
                         const TerrainSelection& selection,
                         const std::function<void(TerrainFace&)>& emit) {
  if (selection.size() != static_cast<std::size_t>(l.tiles()))
    throw std::invalid_argument("level_faces: one split mask per tile");
  const DrawnBlocks drawn(f, l, selection);
  // Faces on the grid's edge, for the surround's corners.
  std::vector<TerrainFace> edge;
  TerrainFace face;
  std::vector<dvec3> lower, upper;  // a block's two triangles, kept across blocks
  std::vector<TerrainBlock> blocks;
  std::vector<int> along;  // a side's corners from smaller neighbours
  const TerrainTones& tt = l.tones;
  const double steep_cos = std::cos(tt.steep_slope * degrees);
  const int cell_columns = f.columns - 1;
  auto cell_class = [&](int i, int j) {
    return tt.cell_class.empty() ? 0
                                 : tt.cell_class[static_cast<std::size_t>(j) *
                                                     static_cast<std::size_t>(cell_columns) +
                                                 static_cast<std::size_t>(i)];
  };
  // The tile's grid points' heights as drawn, each found once per tile (`seen`: the
  // tile a slot was last found for).
  constexpr int side = terrain_tile_cells + 1;
  std::vector<double> heights(side * side);
  std::vector<int> seen(side * side, -1);
  int tile = -1, i0 = 0, j0 = 0;
  auto point = [&](int i, int j) {
    const auto k = static_cast<std::size_t>((j - j0) * side + (i - i0));
    if (seen[k] != tile) seen[k] = tile, heights[k] = drawn.height(i, j);
    return dvec3(f.west + i * f.spacing, f.south + j * f.spacing, heights[k]);
  };
  // The corners that smaller blocks across a side of s cells put on it, into `along`:
  // walking the cells beside the side from (ci, cj), the cell beside its start, along
  // (di, dj), each smaller block's far corner short of the side's end, as offsets from
  // its start (none where one block as large as the side or larger lies across it).
  auto side_corners = [&](int s, int ci, int cj, int di, int dj) {
    along.clear();
    for (int k = 0; k < s;) {
      const TerrainBlock n = drawn.at(ci + k * di, cj + k * dj);
      if (n.size >= s) break;
      k = (di != 0 ? n.i0 - ci : n.j0 - cj) + n.size;
      if (k < s) along.push_back(k);
    }
  };
  for (int t = 0; t < l.tiles(); ++t) {
    drawn.of_tile(t, blocks);
    const TileBox box = tile_box(f, l, t);
    tile = t, i0 = box.i0, j0 = box.j0;
    for (const TerrainBlock& b : blocks) {
      const int s = b.size, ci = b.i0, cj = b.j0;
      const dvec3 sw = point(ci, cj), se = point(ci + s, cj), ne = point(ci + s, cj + s),
                  nw = point(ci, cj + s);
      lower.assign({sw});
      if (cj > 0) {
        side_corners(s, ci, cj - 1, 1, 0);
        for (const int k : along) lower.push_back(point(ci + k, cj));
      }
      lower.push_back(se);
      if (ci + s < cell_columns) {
        side_corners(s, ci + s, cj, 0, 1);
        for (const int k : along) lower.push_back(point(ci + s, cj + k));
      }
      lower.push_back(ne);
      upper.assign({sw, ne});
      if (cj + s < f.rows - 1) {
        side_corners(s, ci, cj + s, 1, 0);
        for (auto k = along.rbegin(); k != along.rend(); ++k)
          upper.push_back(point(ci + *k, cj + s));
      }
      upper.push_back(nw);
      if (ci > 0) {
        side_corners(s, ci - 1, cj, 0, 1);
        for (auto k = along.rbegin(); k != along.rend(); ++k) upper.push_back(point(ci, cj + *k));
      }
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
        face.block = {ci, cj, s, is_lower ? TerrainBlock::Part::lower : TerrainBlock::Part::upper};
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
                                     const TerrainSelection& selection) {
  std::vector<TerrainFace> faces;
  for_each_level_face(f, l, selection, [&](TerrainFace& face) { faces.push_back(face); });
  return faces;
}

void replace_terrain_faces(Environment& env, const TerrainSelection& selection) {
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
  for_each_level_face(f, l, selection, [&](TerrainFace& face) {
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
  std::vector<TerrainFace> faces =
      level_faces(env.terrain, *levels, uniform_selection(*levels, levels->coarsest));
  const std::size_t count = faces.size();
  levels->first_object = append_terrain_objects(env, std::move(faces), where);
  env.levels = std::move(levels);
  return count;
}

}  // namespace aeoss
