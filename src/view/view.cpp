#include "view/view.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include "view/plan_index.hpp"

namespace aeoss {

dvec3 to_station(const Camera& camera, const dvec3& enu) {
  const dvec3 d = enu - camera.position;
  return {glm::dot(d, camera.axes[0]), glm::dot(d, camera.axes[1]), glm::dot(d, camera.axes[2])};
}

ScreenVertex project(const Camera& c, const dvec3& p) {
  return {(p.y / p.x / c.tan_half_h + 1.0) * c.width / 2.0,
          (1.0 - p.z / p.x / c.tan_half_v) * c.height / 2.0, 0.0f};
}

// Not in an anonymous namespace: ViewBuilder::Impl holds these types.
namespace view_internal {

/// A corner on its way through clipping: station point coordinates and tone.
struct ClipVertex {
  dvec3 p;
  double tone;
};

/// Signed distance inside a clip plane (>= 0 is kept), in station point coordinates.
using ClipPlane = double (*)(const dvec3& p, const Camera& c);
double inside_near(const dvec3& p, const Camera& c) { return p.x - c.near; }
double inside_right(const dvec3& p, const Camera& c) { return p.x * c.tan_half_h - p.y; }
double inside_left(const dvec3& p, const Camera& c) { return p.x * c.tan_half_h + p.y; }
double inside_top(const dvec3& p, const Camera& c) { return p.x * c.tan_half_v - p.z; }
double inside_bottom(const dvec3& p, const Camera& c) { return p.x * c.tan_half_v + p.z; }
constexpr ClipPlane clip_planes[] = {inside_near, inside_right, inside_left, inside_top,
                                     inside_bottom};
constexpr int plane_count = static_cast<int>(std::size(clip_planes));

/// clip_planes[k](p, c), the same sums without a call through the table.
inline double inside_plane(int k, const dvec3& p, const Camera& c) {
  switch (k) {
    case 0:
      return inside_near(p, c);
    case 1:
      return inside_right(p, c);
    case 2:
      return inside_left(p, c);
    case 3:
      return inside_top(p, c);
    default:
      return inside_bottom(p, c);
  }
}

/// The point where segment a–b crosses the plane. Computed from the endpoints in a
/// canonical order, so two polygons sharing an edge get bit-identical cut points.
ClipVertex cut(const ClipVertex& a, double da, const ClipVertex& b, double db) {
  const bool swap = std::tie(b.p.x, b.p.y, b.p.z) < std::tie(a.p.x, a.p.y, a.p.z);
  const ClipVertex& p = swap ? b : a;
  const ClipVertex& q = swap ? a : b;
  const double dp = swap ? db : da, dq = swap ? da : db;
  const double t = dp / (dp - dq);
  return {p.p + (q.p - p.p) * t, p.tone + (q.tone - p.tone) * t};
}

/// Sutherland–Hodgman against one plane; `out` receives the kept polygon.
void clip(const std::vector<ClipVertex>& in, ClipPlane plane, const Camera& c,
          std::vector<ClipVertex>& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[i + 1 < n ? i + 1 : 0];
    const double da = plane(a.p, c), db = plane(b.p, c);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(cut(a, da, b, db));
  }
}

constexpr std::uint32_t no_cluster = 0xFFFFFFFFu;

/// The clusters the view orders; an environment without clusters has one per object.
struct ViewCluster {
  std::uint32_t id = 0;
  Layer layer = Layer::solid;
  std::span<const std::uint32_t> objects;  ///< the environment's (or `ViewBuilder::Impl::own`)
  dvec3 lo{0.0}, hi{0.0}, centroid{0.0};
  bool sunk = false;  ///< a solid whose base lies below the terrain somewhere under it
  /// Set while drawing: its box lies inside every plane of the view volume by a margin
  /// (box_side, box_test), so its faces' corners need no clip test.
  bool inside = false;
  int leaf = -1;  ///< tree node that holds it
  double distance = 0.0;
  /// Set: the object stands in planar ground on this face's plane; only its part above
  /// the plane is drawn (the rest is under the ground), so the ground hides none of it.
  const Face* ground = nullptr;
  // Filled while drawing:
  std::uint32_t first_polygon = 0, polygon_count = 0;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, u0 = 1e300, u1 = -1e300;
};

}  // namespace view_internal

using namespace view_internal;

namespace {

/// The box's eight corners in station point coordinates.
void station_corners(const Camera& camera, const dvec3& lo, const dvec3& hi, dvec3 (&out)[8]) {
  for (int i = 0; i < 8; ++i)
    out[i] = to_station(camera, {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
}

/// The margin by which a box's corners must lie outside or inside a plane of the view
/// volume for box_side and box_test to say so: 1e-9 of the largest of the corners'
/// station coordinates (summed, plus 1 m and the near distance). A double rounds to
/// 1.1e-16 of a value, and a point's station coordinates and plane sum take a few
/// roundings of values no larger than that, so any point of the box is found on the
/// same side as all of its corners, whatever its own coordinates.
double side_margin(const Camera& camera, const dvec3 (&corners)[8]) {
  double largest = 0.0;
  for (const dvec3& c : corners)
    largest = std::max(largest, std::abs(c.x) + std::abs(c.y) + std::abs(c.z));
  return 1e-9 * (1.0 + largest + camera.near);
}

/// Where a box lies against the view volume: +1 outside one of its planes (every
/// corner below 0, or with `outside_by_margin` below −side_margin), −1 inside all of
/// them by side_margin (then every point of the box is kept by each plane's test), 0
/// neither. Without `find_inside`, only +1 or 0: no margin is computed and the corners
/// are compared with 0 alone (box_outside).
template <bool find_inside>
int box_sides_of(const Camera& camera, const dvec3& lo, const dvec3& hi, bool outside_by_margin) {
  dvec3 corners[8];
  station_corners(camera, lo, hi, corners);
  const double margin = find_inside ? side_margin(camera, corners) : 0.0;
  const double out_below = find_inside && outside_by_margin ? -margin : 0.0;
  bool inside = true;
  for (int k = 0; k < plane_count; ++k) {
    bool all_out = true;
    for (const dvec3& c : corners) {
      if constexpr (find_inside) {
        const double d = inside_plane(k, c, camera);
        all_out = all_out && d < out_below;
        inside = inside && d > margin;
      } else if (!(inside_plane(k, c, camera) < out_below)) {
        all_out = false;  // (the plane's other corners need no test)
        break;
      }
    }
    if (all_out) return 1;
  }
  return find_inside && inside ? -1 : 0;
}

int box_sides(const Camera& camera, const dvec3& lo, const dvec3& hi, bool outside_by_margin) {
  return box_sides_of<true>(camera, lo, hi, outside_by_margin);
}

/// box_sides outside by the margin: +1 then means every box inside this one is
/// outside the same plane by box_outside's test (each of its corners is), and −1 that
/// box_outside finds no box inside it outside one.
int box_side(const Camera& camera, const dvec3& lo, const dvec3& hi) {
  return box_sides(camera, lo, hi, true);
}

}  // namespace

int box_test(const Camera& camera, const dvec3& lo, const dvec3& hi) {
  return box_sides(camera, lo, hi, false);
}

bool box_outside(const Camera& camera, const dvec3& lo, const dvec3& hi) {
  return box_sides_of<false>(camera, lo, hi, false) > 0;
}

/// Frame 2, lazily: the tree is walked front to back, one leaf at a time.
struct ViewBuilder::Impl {
  const Environment& env;
  const SceneTones& tones;
  const Camera& camera;
  ViewOptions options;
  bool tree = false;
  std::vector<ViewCluster> clusters;
  std::vector<int> tile_of_object;                         ///< index into env.tiles, or -1
  std::vector<std::uint32_t> list;                         ///< every cluster, in priority order
  std::vector<std::pair<std::size_t, std::size_t>> steps;  ///< ranges of `list`, drawn in turn
  std::vector<std::pair<std::size_t, std::size_t>>
      depth_runs;  ///< ranges of `list` to resolve by depth
  std::size_t next_step = 0;
  std::vector<std::size_t> drawn_at;  ///< per drawn cluster: its place in `list`
  ViewStats tree_stats;               ///< what the tree walk culled
  std::vector<std::pair<std::size_t, std::size_t>> order_objects_before;
  bool stats_added = false;
  std::vector<ClipVertex> poly, scratch;
  std::vector<std::uint32_t> objects, leaf, drawn;
  std::vector<std::uint32_t> own;  ///< without the environment's clusters: object o at o
  std::vector<std::pair<std::uint64_t, std::uint32_t>> face_order;
  std::set<std::pair<std::uint32_t, std::uint32_t>> unseparated;
  double pixels_per_tangent = 0.0;
  /// Per cluster, where it lies against the view volume when a node over it told (a
  /// terrain tile under a quadtree node well outside or well inside it, `cull_tiles`; a
  /// solid under a tree node well inside it, `walk_tree`): +1 outside, −1 inside
  /// (box_test's answer for it, so it is not asked), 0 not known.
  std::vector<signed char> known_side;
  /// Per cluster, its faces, side by side: a tile culled whole counts them without
  /// reading its cluster.
  std::vector<int> cluster_faces;

  Impl(const Environment& environment, const SceneTones& scene_tones, const Camera& sensor,
       const ViewOptions& view_options)
      : env(environment), tones(scene_tones), camera(sensor), options(view_options) {
    tree = options.priority_tree && !env.priority.empty() && !env.clusters.empty();
    pixels_per_tangent = camera.width / (2.0 * camera.tan_half_h);
    tile_of_object.assign(env.objects.size(), -1);
    for (std::size_t t = 0; t < env.tiles.size(); ++t)
      if (env.tiles[t].object < env.objects.size())
        tile_of_object[env.tiles[t].object] = static_cast<int>(t);
    if (env.clusters.empty()) {
      own.resize(env.objects.size());
      std::iota(own.begin(), own.end(), 0u);
      for (std::uint32_t o = 0; o < env.objects.size(); ++o) {
        const Object& obj = env.objects[o];
        clusters.push_back(
            {o, obj.layer, {&own[o], 1}, obj.bounds_min, obj.bounds_max, obj.centroid});
      }
    } else {
      clusters.reserve(env.clusters.size());
      cluster_faces.reserve(env.clusters.size());
      for (std::uint32_t c = 0; c < env.clusters.size(); ++c) {
        const Cluster& cl = env.clusters[c];
        clusters.push_back({c, cl.layer, cl.objects, cl.bounds_min, cl.bounds_max, cl.centroid});
      }
    }
    for (ViewCluster& c : clusters) {
      c.distance = glm::length(c.centroid - camera.position);
      int faces = 0;
      for (std::uint32_t o : c.objects) faces += static_cast<int>(env.objects[o].face_count);
      cluster_faces.push_back(faces);
    }
    known_side.assign(clusters.size(), 0);
    if (!env.clusters.empty())
      for (const UnseparatedPair& p : env.unseparated)
        unseparated.insert({std::min(p.a, p.b), std::max(p.a, p.b)});
    // Terrain tiles take the quadtree's order whether or not there are solids (and so a
    // tree) to merge with them.
    if (tree || (options.priority_tree && !env.clusters.empty() && !env.tiles.empty())) {
      order_with_terrain();
    } else {
      // Without the tree: by layer, then by distance; solids sunk into the terrain are
      // resolved by depth with it.
      for (ViewCluster& c : clusters) {
        if (c.layer == Layer::solid && !env.terrain.empty()) {
          const double base = c.lo.z + 0.01;
          for (const dvec2& p :
               {dvec2(c.lo.x, c.lo.y), dvec2(c.hi.x, c.lo.y), dvec2(c.lo.x, c.hi.y),
                dvec2(c.hi.x, c.hi.y), (dvec2(c.lo) + dvec2(c.hi)) / 2.0})
            c.sunk = c.sunk || env.terrain.height_at(p.x, p.y) > base;
        }
      }
      list.resize(clusters.size());
      std::iota(list.begin(), list.end(), 0u);
      std::stable_sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) {
        const ViewCluster &p = clusters[a], &q = clusters[b];
        return std::tie(p.layer, p.distance) < std::tie(q.layer, q.distance);
      });
      if (!list.empty()) steps.push_back({0, list.size()});
    }
  }

  /// The solids in the tree's order: at each node the subtree on the sensor's side of
  /// its plane first, a leaf's clusters by distance; a subtree whose bounds lie outside
  /// the view volume is culled whole.
  void walk_tree(std::int32_t id, std::vector<std::uint32_t>& out, bool inside = false) {
    if (id < 0 || static_cast<std::size_t>(id) >= env.priority.size()) return;
    const PriorityNode& n = env.priority[static_cast<std::size_t>(id)];
    // Under a node well inside the view volume every box is inside (box_test), so
    // neither it nor its clusters are asked.
    if (!inside && n.units > 1) {
      const int side = box_test(camera, n.bounds_min, n.bounds_max);
      if (side > 0) {
        tree_stats.culled_cluster += n.faces;
        tree_stats.culled_cluster_units += n.units;
        return;
      }
      inside = side < 0;
    }
    if (!n.is_leaf()) {
      const bool front = glm::dot(n.normal, camera.position) > n.offset;
      walk_tree(front ? n.front : n.back, out, inside);
      walk_tree(front ? n.back : n.front, out, inside);
      return;
    }
    leaf.assign(n.clusters.begin(), n.clusters.end());
    std::sort(leaf.begin(), leaf.end(), [&](std::uint32_t a, std::uint32_t b) {
      return clusters[a].distance < clusters[b].distance;
    });
    for (std::uint32_t c : leaf) {
      if (c >= clusters.size()) continue;
      clusters[c].leaf = id;
      if (inside) known_side[c] = -1;
      out.push_back(c);
    }
  }

  /// Marks in `known_side` the tiles (`tile_at`, by place) of each node of a quadtree
  /// over them that lies well outside or well inside the view volume (`box_side`), from
  /// the root down: a node so marked whole is not looked into. (On an 11 M-cell grid of
  /// 43 681 tiles, a low pass 40° wide tests some 1 000 nodes a frame here and 1 000
  /// tiles in draw_cluster, where every tile was tested before.)
  void cull_tiles(const std::vector<std::uint32_t>& tile_at, int east, int north) {
    // The nodes' bounds, level by level: level 0 the tiles, each level's node (i, j)
    // the union of (2i, 2j) to (2i + 1, 2j + 1) of the level below.
    struct Box {
      dvec3 lo{std::numeric_limits<double>::infinity()};
      dvec3 hi{-std::numeric_limits<double>::infinity()};
    };
    std::vector<std::vector<Box>> level(1);
    std::vector<std::pair<int, int>> size{{east, north}};
    level[0].resize(static_cast<std::size_t>(east) * static_cast<std::size_t>(north));
    for (std::size_t k = 0; k < tile_at.size(); ++k)
      if (tile_at[k] != no_cluster)
        level[0][k] = {clusters[tile_at[k]].lo, clusters[tile_at[k]].hi};
    while (size.back().first > 1 || size.back().second > 1) {
      const auto [w, h] = size.back();
      const int w2 = (w + 1) / 2, h2 = (h + 1) / 2;
      std::vector<Box> up(static_cast<std::size_t>(w2) * static_cast<std::size_t>(h2));
      const std::vector<Box>& below = level.back();
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
          const Box& b = below[static_cast<std::size_t>(j) * w + i];
          Box& u = up[static_cast<std::size_t>(j / 2) * w2 + i / 2];
          u.lo = glm::min(u.lo, b.lo), u.hi = glm::max(u.hi, b.hi);
        }
      level.push_back(std::move(up));
      size.push_back({w2, h2});
    }
    auto mark = [&](auto&& self, std::size_t l, int i, int j) -> void {
      const auto [w, h] = size[l];
      if (i >= w || j >= h) return;
      const Box& b = level[l][static_cast<std::size_t>(j) * w + i];
      if (!(b.lo.x <= b.hi.x)) return;  // no tile under it
      if (l == 0) return;               // a tile: box_test asks it in draw_cluster
      if (const int side = box_side(camera, b.lo, b.hi); side != 0) {
        const int span = 1 << l;
        for (int tj = j * span; tj < std::min(north, (j + 1) * span); ++tj)
          for (int ti = i * span; ti < std::min(east, (i + 1) * span); ++ti)
            if (const std::uint32_t c = tile_at[static_cast<std::size_t>(tj) * east + ti];
                c != no_cluster)
              known_side[c] = static_cast<signed char>(side);
        return;
      }
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) self(self, l - 1, 2 * i + di, 2 * j + dj);
    };
    mark(mark, level.size() - 1, 0, 0);
  }

  /// The terrain's clusters front to back. The grid's tiles follow the quadtree over
  /// tiles (the quarter holding the sensor, or nearest it, first); the faces outside the
  /// grid lie in the eight regions the grid's edge lines cut the plane into, which are
  /// ordered by those lines: first by row (south, middle, north: the sensor's first,
  /// then outward), then by column within the row. A region of several faces is
  /// resolved by depth.
  std::vector<std::uint32_t> terrain_order(std::vector<std::pair<std::size_t, std::size_t>>& runs) {
    const HeightField& f = env.terrain;
    const bool grid = !f.empty();
    const double gx0 = f.west, gy0 = f.south, gx1 = f.west + (f.columns - 1) * f.spacing,
                 gy1 = f.south + (f.rows - 1) * f.spacing;
    auto band = [](double v, double lo, double hi) { return v < lo ? 0 : v > hi ? 2 : 1; };
    const int eye_row = grid ? band(camera.position.y, gy0, gy1) : 1;
    const int eye_col = grid ? band(camera.position.x, gx0, gx1) : 1;
    const double tile_size = f.spacing * terrain_tile_cells;
    const double tx = grid ? (camera.position.x - gx0) / tile_size : 0.0;
    const double ty = grid ? (camera.position.y - gy0) / tile_size : 0.0;
    int levels = 0;
    if (grid) {
      const int cells = std::max(f.columns, f.rows) - 1;
      const int tiles = (cells + terrain_tile_cells - 1) / terrain_tile_cells;
      while ((1 << levels) < tiles) ++levels;
    }
    struct Item {
      int region;         // row rank · 3 + column rank
      std::uint64_t key;  // tiles: quadtree key
      double distance;
      std::uint32_t cluster;
      bool tile = false;  // a grid tile (of tile_at)
    };
    auto before = [](const Item& a, const Item& b) {
      return std::tie(a.region, a.key, a.distance) < std::tie(b.region, b.key, b.distance);
    };
    // The grid's tiles by place (each tile's key follows from its place, and their order
    // from a walk of the quadtree, so they need no sort); the other terrain clusters are
    // sorted, then merged with them.
    const int tiles_east = grid ? (f.columns - 1 + terrain_tile_cells - 1) / terrain_tile_cells : 0;
    const int tiles_north = grid ? (f.rows - 1 + terrain_tile_cells - 1) / terrain_tile_cells : 0;
    std::vector<std::uint32_t> tile_at(
        static_cast<std::size_t>(tiles_east) * static_cast<std::size_t>(tiles_north), no_cluster);
    const int tile_region = std::abs(1 - eye_row) * 3 + std::abs(1 - eye_col);
    std::vector<Item> items;
    std::size_t tile_count = 0;
    for (std::uint32_t c = 0; c < clusters.size(); ++c) {
      const ViewCluster& k = clusters[c];
      if (k.layer != Layer::terrain) continue;
      const int t = k.objects.size() == 1 ? tile_of_object[k.objects[0]] : -1;
      if (grid && t >= 0 && !env.tiles[static_cast<std::size_t>(t)].blocks.empty()) {
        const TerrainBlock& b = env.tiles[static_cast<std::size_t>(t)].blocks.front();
        const int ti = b.i0 / terrain_tile_cells, tj = b.j0 / terrain_tile_cells;
        if (ti < 0 || tj < 0 || ti >= tiles_east || tj >= tiles_north)
          throw std::logic_error("terrain_order: a tile outside its grid");
        std::uint32_t& slot = tile_at[static_cast<std::size_t>(tj) * tiles_east + ti];
        if (slot != no_cluster) throw std::logic_error("terrain_order: two clusters of one tile");
        slot = c, ++tile_count;
        continue;
      }
      int region = 0;
      if (grid) {
        const dvec2 centre = (dvec2(k.lo) + dvec2(k.hi)) / 2.0;
        region = std::abs(band(centre.y, gy0, gy1) - eye_row) * 3 +
                 std::abs(band(centre.x, gx0, gx1) - eye_col);
      }
      items.push_back({region, 0, k.distance, c, false});
    }
    std::sort(items.begin(), items.end(), before);
    if (tile_count > 0) cull_tiles(tile_at, tiles_east, tiles_north);
    // A node of 2^(level + 1) tiles a side at (ox, oy): its quarters in the order of their
    // two bits of the key, (qy, qx) from (0, 0), where a quarter's bit is 0 on the
    // sensor's side of the node's middle (qx = east quarter != sensor east of the middle).
    std::vector<Item> tiles;
    tiles.reserve(tile_count);
    auto walk = [&](auto&& self, int level, int ox, int oy, std::uint64_t key) -> void {
      if (ox >= tiles_east || oy >= tiles_north) return;
      if (level < 0) {
        const std::uint32_t c = tile_at[static_cast<std::size_t>(oy) * tiles_east + ox];
        if (c != no_cluster) tiles.push_back({tile_region, key, clusters[c].distance, c, true});
        return;
      }
      const int half = 1 << level;
      const int east_first = tx >= ox + half, north_first = ty >= oy + half;
      for (int qy = 0; qy < 2; ++qy)
        for (int qx = 0; qx < 2; ++qx)
          self(self, level - 1, ox + ((qx ^ east_first) ? half : 0),
               oy + ((qy ^ north_first) ? half : 0),
               key << 2 | static_cast<std::uint64_t>(qy) << 1 | static_cast<std::uint64_t>(qx));
    };
    if (tile_count > 0) walk(walk, levels - 1, 0, 0, 0);
    {
      std::vector<Item> merged(items.size() + tiles.size());
      std::merge(items.begin(), items.end(), tiles.begin(), tiles.end(), merged.begin(), before);
      items.swap(merged);
    }
    // (A tile of tile_at is a tile object; another cluster is asked.)
    auto tile_object = [&](const Item& item) {
      return item.tile || (clusters[item.cluster].objects.size() == 1 &&
                           tile_of_object[clusters[item.cluster].objects[0]] >= 0);
    };
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < items.size(); ++i) {
      out.push_back(items[i].cluster);
      if (!grid || tile_object(items[i])) continue;
      std::size_t j = i;
      while (j + 1 < items.size() && items[j + 1].region == items[i].region &&
             items[j + 1].key == 0 && !tile_object(items[j + 1]))
        ++j;
      if (j > i) runs.push_back({i, j});
      for (std::size_t k = i + 1; k <= j; ++k) out.push_back(items[k].cluster);
      i = j;
    }
    return out;
  }

  /// Whether the grid's surface over cells meeting [lo, hi] may hide what stands there:
  /// whether its most above the lowest sight line from the sensor (at height eye_z)
  /// falling to `base` over `reach`, added to `sight`, exceeds `sight` + `eps`. Rounding
  /// is monotone, so that holds of the most exactly when it holds of some grid point: the
  /// scan stops at the first, and starts at the corner farthest from the sensor, where
  /// sight lines run lowest.
  [[nodiscard]] bool grid_rises(const dvec2& lo, const dvec2& hi, const dvec2& eye, double eye_z,
                                double base, double reach, double sight, double eps) const {
    const HeightField& f = env.terrain;
    auto index = [&](double v, double origin, int count) {
      return std::clamp(static_cast<int>(std::floor((v - origin) / f.spacing)), 0, count - 1);
    };
    const int i0 = index(lo.x, f.west, f.columns),
              i1 = std::min(f.columns - 1, index(hi.x, f.west, f.columns) + 1);
    const int j0 = index(lo.y, f.south, f.rows),
              j1 = std::min(f.rows - 1, index(hi.y, f.south, f.rows) + 1);
    if (i0 > i1 || j0 > j1) return false;
    const double enough = sight + eps;
    // Farthest first: from the column and row of [i0, i1] × [j0, j1] away from the sensor.
    const bool west_first = eye.x > f.west + 0.5 * (i0 + i1) * f.spacing;
    const bool south_first = eye.y > f.south + 0.5 * (j0 + j1) * f.spacing;
    for (int jj = 0; jj <= j1 - j0; ++jj) {
      const int j = south_first ? j0 + jj : j1 - jj;
      for (int ii = 0; ii <= i1 - i0; ++ii) {
        const int i = west_first ? i0 + ii : i1 - ii;
        const dvec2 p(f.west + i * f.spacing, f.south + j * f.spacing);
        const double fraction = std::min(1.0, glm::length(p - eye) / reach);
        const double line = eye_z + fraction * (base - eye_z);
        if (f.heights[static_cast<std::size_t>(j) * f.columns + i] - line + sight > enough)
          return true;
      }
    }
    return false;
  }

  /// A terrain cluster's faces, each with its bounds in plan (built on first use).
  struct PlanFace {
    const Face* face;
    dvec2 lo, hi;
  };
  std::vector<std::vector<PlanFace>> plan_faces_;  ///< per cluster (terrain only, when asked)
  const std::vector<PlanFace>& plan_faces(std::uint32_t c) {
    if (plan_faces_.size() < clusters.size()) plan_faces_.resize(clusters.size());
    std::vector<PlanFace>& out = plan_faces_[c];
    if (!out.empty()) return out;
    const Object& object = env.objects[clusters[c].objects[0]];
    for (std::uint32_t f = object.first_face; f < object.first_face + object.face_count; ++f) {
      PlanFace pf{&env.faces[f], dvec2(std::numeric_limits<double>::infinity()),
                  dvec2(-std::numeric_limits<double>::infinity())};
      for (const std::uint32_t v : env.faces[f].vertices)
        pf.lo = glm::min(pf.lo, dvec2(env.vertices[v])),
        pf.hi = glm::max(pf.hi, dvec2(env.vertices[v]));
      out.push_back(pf);
    }
    return out;
  }

  /// Whether the sensor and every corner of cluster o lie on the upper side of face f's
  /// plane (or in it): then no sight line to o crosses the plane, and f hides none of o
  /// (a road lying on the ground's plane, seen from above it). Exact for every plane
  /// asked, in any order: the corners are the compiler's (`Cluster::corners`, lowest
  /// first, so a solid sunk into the ground is answered by its first).
  [[nodiscard]] bool above_plane(const ViewCluster& o, const Face& f) const {
    constexpr double eps = 1e-6;
    if (!(f.normal.z > 0.0) || !(glm::dot(f.normal, camera.position) - f.offset > eps))
      return false;
    // The cluster's bounds hold its corners: where their lowest point lies above the
    // plane by more than the rounding of the sums below, so does every corner.
    double lowest = -f.offset, scale = std::abs(f.offset);
    for (int axis = 0; axis < 3; ++axis) {
      lowest += f.normal[axis] * (f.normal[axis] >= 0.0 ? o.lo[axis] : o.hi[axis]);
      scale += std::abs(f.normal[axis]) * std::max(std::abs(o.lo[axis]), std::abs(o.hi[axis]));
    }
    if (lowest - 16.0 * std::numeric_limits<double>::epsilon() * scale >= -eps) return true;
    for (const std::uint32_t v : env.clusters[o.id].corners)
      if (glm::dot(f.normal, env.vertices[v]) - f.offset < -eps) return false;
    return true;
  }

  /// The highest the faces of terrain cluster c that may hide part of o rise over the
  /// rectangle [lo, hi] in plan: each face whose bounds meet it and that o does not lie
  /// above (`above_plane`), its plane's highest corner over the common rectangle (a
  /// face upright in plan: +infinity). Stops once above `enough`.
  double planes_top(std::uint32_t c, const dvec2& lo, const dvec2& hi, double enough,
                    const ViewCluster& o) {
    double top = -std::numeric_limits<double>::infinity();
    for (const PlanFace& pf : plan_faces(c)) {
      const dvec2 a = glm::max(pf.lo, lo), b = glm::min(pf.hi, hi);
      if (a.x > b.x || a.y > b.y) continue;
      const Face& face = *pf.face;
      if (above_plane(o, face)) continue;
      if (!(std::abs(face.normal.z) > 1e-9)) return std::numeric_limits<double>::infinity();
      for (const dvec2 q : {a, b, dvec2(a.x, b.y), dvec2(b.x, a.y)})
        top = std::max(top,
                       (face.offset - face.normal.x * q.x - face.normal.y * q.y) / face.normal.z);
      if (top > enough) break;
    }
    return top;
  }

  static bool same_plane(const Face& a, const Face& b) {
    return glm::dot(a.normal, b.normal) > 1.0 - 1e-12 && std::abs(a.offset - b.offset) <= 1e-6;
  }

  /// The one face of a cluster of one object with one face, else null.
  [[nodiscard]] const Face* single_face(std::uint32_t c) const {
    const ViewCluster& k = clusters[c];
    if (k.objects.size() != 1 || env.objects[k.objects[0]].face_count != 1) return nullptr;
    return &env.faces[env.objects[k.objects[0]].first_face];
  }

  /// A cluster's bounds, kept side by side for the loops over object pairs below.
  struct Bounds {
    dvec3 lo, hi;
    bool solid;
  };
  [[nodiscard]] Bounds bounds_of(std::uint32_t c) const {
    return {clusters[c].lo, clusters[c].hi, clusters[c].layer == Layer::solid};
  }

  /// Whether solid q may hide part of o: it overlaps, in plan, what lies between the
  /// sensor and o, and no axis-aligned plane between them has the sensor on o's side.
  [[nodiscard]] bool may_hide(const Bounds& q, const Bounds& o) const {
    const dvec3& eye = camera.position;
    if (!q.solid || q.lo.x > std::max(o.hi.x, eye.x) || std::min(o.lo.x, eye.x) > q.hi.x ||
        q.lo.y > std::max(o.hi.y, eye.y) || std::min(o.lo.y, eye.y) > q.hi.y)
      return false;
    for (int axis = 0; axis < 3; ++axis) {
      if (q.hi[axis] <= o.lo[axis] && eye[axis] >= q.hi[axis]) return false;
      if (q.lo[axis] >= o.hi[axis] && eye[axis] <= q.lo[axis]) return false;
    }
    return true;
  }

  /// The bounds in plan of a set of solids (empty: lo > hi), grown as solids join it.
  struct PlanBox {
    dvec2 lo{std::numeric_limits<double>::infinity()};
    dvec2 hi{-std::numeric_limits<double>::infinity()};
    void add(const Bounds& b) {
      if (b.solid) lo = glm::min(lo, dvec2(b.lo)), hi = glm::max(hi, dvec2(b.hi));
    }
  };

  /// Whether `may_hide` is false for o and every solid within `set`: its test in plan
  /// fails for the set's bounds, so it fails for each of them.
  [[nodiscard]] bool none_may_hide(const PlanBox& set, const Bounds& o) const {
    const dvec3& eye = camera.position;
    return set.lo.x > std::max(o.hi.x, eye.x) || std::min(o.lo.x, eye.x) > set.hi.x ||
           set.lo.y > std::max(o.hi.y, eye.y) || std::min(o.lo.y, eye.y) > set.hi.y;
  }

  /// Objects `objs` (in the tree's order, decals last) at their terrain places: a solid
  /// placed after an object over several terrain clusters that comes before it in the
  /// tree's order and may hide it (a missile on a launch pad that spans tiles) is moved
  /// up to the pad's place, where it goes before the pad. It moves only if no object it
  /// would now precede may hide it (that would be a wrong order), and only if no terrain
  /// from the new place to the old one may hide it (else the move trades the pair's
  /// depth run for a run from it to that terrain). Otherwise it stays, and the pair is
  /// resolved by depth below.
  void hoist_onto_several(const std::vector<std::uint32_t>& objs, std::vector<std::size_t>& place,
                          const std::vector<long>& last_hider, const std::vector<char>& several,
                          std::size_t places) const {
    std::vector<Bounds> box(objs.size());
    for (std::size_t k = 0; k < objs.size(); ++k) box[k] = bounds_of(objs[k]);
    // The objects at each place, in the tree's order, and the bounds of its solids (grown
    // as objects join, kept as objects leave): a place whose solids' bounds none may hide
    // is passed over whole.
    std::vector<std::vector<std::uint32_t>> at(places + 1);
    std::vector<PlanBox> at_box(places + 1);
    for (std::uint32_t k = 0; k < objs.size(); ++k)
      at[place[k]].push_back(k), at_box[place[k]].add(box[k]);
    std::vector<std::uint32_t> candidates;
    for (std::size_t j = 0; j < objs.size(); ++j) {
      if (!several[j] || clusters[objs[j]].layer == Layer::terrain) continue;
      // Candidates come before j in the tree's order but after it in the list. Only a
      // candidate's own move changes its place, so they are found first, then moved in
      // the tree's order.
      candidates.clear();
      for (std::size_t p = place[j] + 1; p <= places; ++p) {
        if (none_may_hide(at_box[p], box[j])) continue;
        for (const std::uint32_t m : at[p]) {
          if (m >= j) break;
          if (last_hider[m] < static_cast<long>(place[j]) && may_hide(box[m], box[j]))
            candidates.push_back(m);
        }
      }
      std::sort(candidates.begin(), candidates.end());
      for (const std::uint32_t m : candidates) {
        // The objects m would move in front of: those after j's place, up to its own
        // (before it in the tree's order).
        bool safe = true;
        for (std::size_t p = place[j] + 1; p <= place[m] && safe; ++p) {
          if (none_may_hide(at_box[p], box[m])) continue;
          for (const std::uint32_t i : at[p]) {
            if (i >= m) break;
            if (may_hide(box[i], box[m])) {
              safe = false;
              break;
            }
          }
        }
        if (!safe) continue;
        std::vector<std::uint32_t>& from = at[place[m]];
        from.erase(std::find(from.begin(), from.end(), m));
        std::vector<std::uint32_t>& to = at[place[j]];
        to.insert(std::lower_bound(to.begin(), to.end(), m), m);
        at_box[place[j]].add(box[m]);
        place[m] = place[j];
      }
    }
  }

  /// The objects to merge with the terrain: the solids in the tree's order, then the
  /// decals by distance.
  std::vector<std::uint32_t> objects_in_order() {
    std::vector<std::uint32_t> objs;
    walk_tree(0, objs);
    std::vector<std::uint32_t> decals;
    for (std::uint32_t c = 0; c < clusters.size(); ++c)
      if (clusters[c].layer == Layer::decal) decals.push_back(c);
    std::sort(decals.begin(), decals.end(), [&](std::uint32_t a, std::uint32_t b) {
      return clusters[a].distance < clusters[b].distance;
    });
    objs.insert(objs.end(), decals.begin(), decals.end());
    return objs;
  }

  static constexpr double terrain_eps = 1e-6;

  /// Per object: the terrain cluster it goes before (`place`; the first under it), whether
  /// it lies over several, the last terrain cluster that may hide it (`last_hider`, −1:
  /// none), and whether every terrain under it or that may hide it is one plane
  /// (`planar`, `plane_of`).
  void place_on_terrain(const std::vector<std::uint32_t>& objs,
                        const std::vector<std::uint32_t>& terrain, std::vector<std::size_t>& place,
                        std::vector<long>& last_hider, std::vector<char>& several,
                        std::vector<char>& planar, std::vector<const Face*>& plane_of) {
    const std::size_t n = terrain.size();
    constexpr double eps = terrain_eps;
    double highest = -std::numeric_limits<double>::infinity();
    for (std::uint32_t t : terrain) highest = std::max(highest, clusters[t].hi.z);
    // The terrain clusters' bounds side by side, for the loops over them per object.
    struct Box {
      dvec2 lo, hi;
      double top;
    };
    std::vector<Box> boxes(n);
    for (std::size_t p = 0; p < n; ++p) {
      const ViewCluster& t = clusters[terrain[p]];
      boxes[p] = {dvec2(t.lo), dvec2(t.hi), t.hi.z};
    }
    auto overlaps = [](const Box& t, dvec2 lo, dvec2 hi) {
      return t.lo.x <= hi.x + eps && lo.x <= t.hi.x + eps && t.lo.y <= hi.y + eps &&
             lo.y <= t.hi.y + eps;
    };
    const dvec2 eye(camera.position);
    // Terrain cluster c joins object k's ground: one plane so far, or not.
    auto join_plane = [&](std::size_t k, std::uint32_t c) {
      const Face* face = single_face(c);
      if (!face || (plane_of[k] && !same_plane(*face, *plane_of[k])))
        planar[k] = 0;
      else
        plane_of[k] = face;
    };
    // Places whose bounds may meet a rectangle: with many terrain clusters (a grid's
    // tiles), from buckets over them, else all. A place whose bounds meet neither the
    // object's footprint nor the rectangle between the sensor and it (which holds the
    // footprint) changes nothing below, so only those the index gives are visited.
    PlanIndex index(
        n, [&](std::size_t p) { return boxes[p].lo; }, [&](std::size_t p) { return boxes[p].hi; },
        4.0 * eps);
    std::vector<std::uint32_t> near;
    for (std::size_t k = 0; k < objs.size(); ++k) {
      const ViewCluster& o = clusters[objs[k]];
      const dvec2 lo(o.lo), hi(o.hi);
      // Terrain after the last cluster under the object comes after everything of the
      // terrain between the sensor and the object, in the terrain's order: it hides none
      // (and lies under none of the object), so the loop below ends there.
      std::size_t last_under = n;
      if (index.gather(lo, hi, n, near)) {
        for (std::size_t q = near.size(); q-- > 0;)
          if (overlaps(boxes[near[q]], lo, hi)) {
            last_under = near[q];
            break;
          }
      } else {
        for (std::size_t p = n; p-- > 0;)
          if (overlaps(boxes[p], lo, hi)) {
            last_under = p;
            break;
          }
      }
      const std::size_t end = last_under < n ? last_under + 1 : n;
      const double base = std::min(camera.position.z, o.lo.z);
      const bool can_hide = highest > base + eps;
      const dvec2 between_lo = glm::min(lo, eye), between_hi = glm::max(hi, eye);
      // The nearest point of the footprint, in plan: sight lines to the object fall from
      // the sensor's height towards the base no faster than over that distance.
      const double reach = glm::length(glm::max(glm::max(lo - eye, eye - hi), dvec2(0.0)));
      const double eye_z = camera.position.z;
      // Place p: whether it lies under the object, and whether it may hide it.
      auto visit = [&](std::size_t p) __attribute__((always_inline)) {
        const Box& t = boxes[p];
        if (overlaps(t, lo, hi)) {
          several[k] = several[k] || place[k] != n;
          place[k] = std::min(place[k], p);
          join_plane(k, terrain[p]);
        }
        if (!can_hide || !(t.top > base + eps) || !overlaps(t, between_lo, between_hi)) return;
        // The part of the cluster between the sensor and the object, in plan.
        const dvec2 part_lo = glm::max(t.lo, between_lo), part_hi = glm::min(t.hi, between_hi);
        // The lowest a sight line from the sensor to the object (at or above its base)
        // passes over that part: at its far corner from the sensor.
        double sight = base;
        if (eye_z > base && reach > 0.0) {
          const dvec2 far(
              std::abs(part_lo.x - eye.x) > std::abs(part_hi.x - eye.x) ? part_lo.x : part_hi.x,
              std::abs(part_lo.y - eye.y) > std::abs(part_hi.y - eye.y) ? part_lo.y : part_hi.y);
          const double fraction = std::min(1.0, glm::length(far - eye) / reach);
          sight = eye_z + fraction * (base - eye_z);
        }
        // The highest its ground rises there (not for a grid tile of several faces, which
        // its heights answer below): over each face whose bounds meet the part, its
        // plane's highest over their common rectangle.
        const ViewCluster& tc = clusters[terrain[p]];
        double top = t.top;
        if (tc.objects.size() == 1 &&
            (tile_of_object[tc.objects[0]] < 0 || single_face(terrain[p])))
          top = std::min(t.top, planes_top(terrain[p], part_lo, part_hi, sight + eps, o));
        // A grid tile that may rise above that: its heights, each against the sight line's
        // lowest at its own distance from the sensor.
        bool rises = top > sight + eps;
        if (rises && tile_of_object[clusters[terrain[p]].objects[0]] >= 0 &&
            clusters[terrain[p]].objects.size() == 1 && eye_z > base && reach > 0.0)
          rises = grid_rises(part_lo, part_hi, eye, eye_z, base, reach, sight, eps);
        if (rises) {
          last_hider[k] = static_cast<long>(p);
          join_plane(k, terrain[p]);
        }
      };
      if (index.gather(between_lo, between_hi, end, near)) {
        for (const std::uint32_t p : near) visit(p);
      } else {
        for (std::size_t p = 0; p < end; ++p) visit(p);
      }
    }
  }

  /// An object whose ground and whatever terrain could hide it lie on one plane, with the
  /// sensor above that plane, is drawn cut to the plane: then nothing of the plane hides
  /// it. (With only the terrain that may hide it on that plane, a road cut to one tile's
  /// plane lost its stretch over a tile a little lower.)
  void cut_to_planar_ground(const std::vector<std::uint32_t>& objs, std::vector<long>& last_hider,
                            const std::vector<char>& planar,
                            const std::vector<const Face*>& plane_of) {
    constexpr double eps = terrain_eps;
    for (std::size_t k = 0; k < objs.size(); ++k) {
      const Face* face = plane_of[k];
      if (last_hider[k] < 0 || !planar[k] || !face) continue;
      if (!(glm::dot(face->normal, camera.position) - face->offset > eps) || face->normal.z <= 0.0)
        continue;
      clusters[objs[k]].ground = face;
      last_hider[k] = -1;
    }
  }

  /// The objects (and their places and hiders) sorted by place, stably; the runs of
  /// objects that moved past an object over several terrain clusters and may hide it
  /// into `order_objects_before`.
  void sort_by_place(std::vector<std::uint32_t>& objs, std::vector<std::size_t>& place,
                     std::vector<long>& last_hider, const std::vector<char>& several) {
    std::vector<std::size_t> by_place(objs.size());
    std::iota(by_place.begin(), by_place.end(), std::size_t{0});
    std::stable_sort(by_place.begin(), by_place.end(),
                     [&](std::size_t x, std::size_t y) { return place[x] < place[y]; });
    {
      std::vector<std::uint32_t> sorted;
      std::vector<std::size_t> sorted_place;
      std::vector<long> sorted_hider;
      std::vector<char> sorted_several;
      for (std::size_t i : by_place) {
        sorted.push_back(objs[i]), sorted_place.push_back(place[i]);
        sorted_hider.push_back(last_hider[i]), sorted_several.push_back(several[i]);
      }
      // Ranks in the first order, to find objects that moved past an object of several.
      std::vector<std::size_t> rank(objs.size());
      for (std::size_t j = 0; j < by_place.size(); ++j) rank[j] = by_place[j];
      order_objects_before.clear();
      std::vector<Bounds> box(sorted.size());
      for (std::size_t k = 0; k < sorted.size(); ++k) box[k] = bounds_of(sorted[k]);
      // Each place's run of the sorted list and its solids' bounds: the scan from the end
      // passes over a run whose solids' bounds none may hide whole. Within j's own place,
      // the stable sort keeps the first order, so only later places can hold one that
      // moved past j.
      std::vector<std::size_t> run_end;  // per run: one past its last entry
      std::vector<PlanBox> run_box;
      std::vector<std::size_t> run_of(sorted.size());
      for (std::size_t k = 0; k < sorted.size(); ++k) {
        if (k == 0 || sorted_place[k] != sorted_place[k - 1])
          run_end.push_back(k), run_box.emplace_back();
        run_end.back() = k + 1;
        run_box.back().add(box[k]);
        run_of[k] = run_end.size() - 1;
      }
      for (std::size_t j = 0; j < sorted.size(); ++j) {
        if (!sorted_several[j] || clusters[sorted[j]].layer == Layer::terrain) continue;
        std::size_t last = j;
        for (std::size_t r = run_end.size(); r-- > run_of[j] + 1 && last == j;) {
          if (none_may_hide(run_box[r], box[j])) continue;
          for (std::size_t m = run_end[r]; m-- > run_end[r - 1];)
            if (rank[m] < rank[j] && may_hide(box[m], box[j])) {
              last = m;
              break;
            }
        }
        if (last > j) order_objects_before.push_back({j, last});
      }
      objs = std::move(sorted), place = std::move(sorted_place);
      last_hider = std::move(sorted_hider);
    }
  }

  /// The steps drawn in turn: single entries of the list, except each range (sorted;
  /// overlapping ones joined), drawn in one step.
  void make_steps(std::vector<std::pair<std::size_t, std::size_t>> ranges) {
    std::sort(ranges.begin(), ranges.end());
    std::size_t at = 0;
    for (const auto& r : ranges) {
      for (; at < r.first; ++at) steps.push_back({at, at + 1});
      if (at > r.first) {
        steps.back().second = std::max(steps.back().second, r.second + 1);
        at = std::max(at, r.second + 1);
        continue;
      }
      steps.push_back({r.first, r.second + 1});
      at = r.second + 1;
    }
    for (; at < list.size(); ++at) steps.push_back({at, at + 1});
  }

  /// The priority list: the solids in the tree's order and the decals by distance,
  /// merged with the terrain front to back. An object goes before the first terrain
  /// cluster under it (its footprint's), and no later than the objects after it. A
  /// terrain cluster can hide an object only if it lies, in plan, between the sensor and
  /// the object's footprint and rises above the lower of the sensor and the object's
  /// base; where such a cluster comes after the object's place, the object and the
  /// terrain from its place to that cluster are resolved by depth.
  void order_with_terrain() {
    std::vector<std::uint32_t> objs = objects_in_order();
    std::vector<std::pair<std::size_t, std::size_t>> terrain_runs;
    const std::vector<std::uint32_t> terrain = terrain_order(terrain_runs);
    const std::size_t n = terrain.size();
    std::vector<std::size_t> place(objs.size(), n);
    std::vector<long> last_hider(objs.size(), -1);
    std::vector<char> several(objs.size(), 0);  // over more than one terrain cluster
    std::vector<char> planar(objs.size(), 1);   // its ground and what may hide it: one plane
    std::vector<const Face*> plane_of(objs.size(), nullptr);
    place_on_terrain(objs, terrain, place, last_hider, several, planar, plane_of);
    // Objects by the terrain cluster they go before, then in their own order: an object
    // over one terrain cluster can hide another only from a place no later than the
    // other's. An object over several keeps its place before the first; an object of the
    // tree's order (or, for a decal, a solid) placed after it that comes before it in
    // that order and may hide it is resolved with it by depth.
    // An object whose ground and whatever terrain could hide it lie on one plane, with
    // the sensor above it, is drawn cut to the plane: then nothing of the plane hides it.
    cut_to_planar_ground(objs, last_hider, planar, plane_of);
    hoist_onto_several(objs, place, last_hider, several, n);
    sort_by_place(objs, place, last_hider, several);
    // The merged list, with each object's place and each terrain cluster's.
    std::vector<std::size_t> object_at(objs.size()), terrain_at(n);
    std::size_t k = 0;
    for (std::size_t p = 0; p <= n; ++p) {
      for (; k < objs.size() && place[k] == p; ++k)
        object_at[k] = list.size(), list.push_back(objs[k]);
      if (p < n) terrain_at[p] = list.size(), list.push_back(terrain[p]);
    }
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    for (std::size_t i = 0; i < objs.size(); ++i)
      if (last_hider[i] >= static_cast<long>(place[i]))
        depth_runs.push_back({object_at[i], terrain_at[static_cast<std::size_t>(last_hider[i])]});
    for (const auto& [a, b] : terrain_runs) depth_runs.push_back({terrain_at[a], terrain_at[b]});
    for (const auto& [a, b] : order_objects_before)
      depth_runs.push_back({object_at[a], object_at[b]});
    ranges = depth_runs;
    // A leaf's clusters are drawn in one step, so that the pairs among them are found.
    std::vector<std::pair<std::size_t, std::size_t>> leaf_range(env.priority.size(), {SIZE_MAX, 0});
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const int leaf_id = clusters[objs[i]].leaf;
      if (leaf_id < 0) continue;
      auto& r = leaf_range[static_cast<std::size_t>(leaf_id)];
      r.first = std::min(r.first, object_at[i]), r.second = std::max(r.second, object_at[i]);
    }
    for (const auto& r : leaf_range)
      if (r.first != SIZE_MAX && r.second > r.first) ranges.push_back(r);
    make_steps(std::move(ranges));
  }

  /// The element rectangle [x0, x1) × [y0, y1) a box can touch on screen; false when
  /// some corner is not in front of the sensor (the box's extent is then unknown).
  bool screen_rect(const dvec3& lo, const dvec3& hi, int& x0, int& y0, int& x1, int& y1) const {
    double a = 1e300, b = -1e300, c = 1e300, d = -1e300;
    for (int i = 0; i < 8; ++i) {
      const dvec3 p =
          to_station(camera, {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
      if (!(p.x >= camera.near)) return false;
      const ScreenVertex s = project(camera, p);
      a = std::min(a, s.x), b = std::max(b, s.x), c = std::min(c, s.y), d = std::max(d, s.y);
    }
    // The projection of a point of the box lies within the hull of its corners'; a
    // margin of a millionth of an element holds the rounding of the faces' own
    // projections (on the shipped paths they lie at most 3e-14 of an element outside).
    constexpr double margin = 1e-6;
    auto element = [](double v, int size) {
      return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(size)));
    };
    x0 = element(std::floor(a - margin), camera.width);
    x1 = element(std::ceil(b + margin), camera.width);
    y0 = element(std::floor(c - margin), camera.height);
    y1 = element(std::ceil(d + margin), camera.height);
    return true;
  }

  /// Whether everything a box could draw is behind elements already closed.
  bool hidden(const dvec3& lo, const dvec3& hi, const CoverageQuery* coverage) const {
    if (!coverage) return false;
    int x0, y0, x1, y1;
    if (!screen_rect(lo, hi, x0, y0, x1, y1)) return false;
    return coverage->closed(x0, y0, x1, y1);
  }

  /// A terrain tile's faces in its quadtree's front-to-back order: each face's key
  /// interleaves, level by level, which quarter of the node it is in, counted from the
  /// quarter nearest the sensor; a cell's two triangles, the one on the sensor's side of
  /// the diagonal first.
  void tile_faces(const Object& object, const TerrainTile& tile) {
    const HeightField& f = env.terrain;
    const double ex = (camera.position.x - f.west) / f.spacing;
    const double ey = (camera.position.y - f.south) / f.spacing;
    face_order.clear();
    auto leaf_key = [&](int i0, int j0) {
      std::uint64_t key = 0;
      for (int half = terrain_tile_cells / 2; half >= 1; half /= 2) {
        const int mask = ~(2 * half - 1);
        const double mx = (i0 & mask) + half, my = (j0 & mask) + half;
        const bool east = (i0 & half) != 0, north = (j0 & half) != 0;
        const bool qx = east != (ex >= mx), qy = north != (ey >= my);
        key = key << 2 | static_cast<std::uint64_t>(qy) << 1 | static_cast<std::uint64_t>(qx);
      }
      return key << 1;
    };
    for (std::size_t k = 0; k < tile.blocks.size(); ++k) {
      const TerrainBlock& b = tile.blocks[k];
      const std::uint32_t face = object.first_face + static_cast<std::uint32_t>(k);
      std::uint64_t key;
      if (b.part == TerrainBlock::Part::rectangle) {
        // Its first cell's place or its last's (TerrainTile): last where the sensor is on
        // the side of its plane its quadtree node lies on.
        const Face& plane = env.faces[face];
        const bool sensor_above = glm::dot(plane.normal, camera.position) > plane.offset;
        const bool last = sensor_above == (b.ground > 0);
        key = last ? 0 : ~std::uint64_t{0};
        for (int j = b.j0; j < b.j0 + b.north; ++j)
          for (int i = b.i0; i < b.i0 + b.size; ++i)
            key = last ? std::max(key, leaf_key(i, j)) : std::min(key, leaf_key(i, j));
      } else {
        key = leaf_key(b.i0, b.j0);
        if (b.part != TerrainBlock::Part::square) {
          const bool sensor_south_east = ex - b.i0 > ey - b.j0;
          key |= (b.part == TerrainBlock::Part::lower) != sensor_south_east;
        }
      }
      face_order.emplace_back(key, face);
    }
    std::sort(face_order.begin(), face_order.end());
  }

  /// Whether some corner of the face lies above the ground plane (`cut_to_ground` keeps
  /// something of it).
  [[nodiscard]] bool above_ground(const Face& face, const Face& ground) const {
    for (const std::uint32_t v : face.vertices)
      if (glm::dot(ground.normal, env.vertices[v]) - ground.offset > 0.0) return true;
    return false;
  }

  /// The face's corners cut to the part above the ground plane, into `poly`; false when
  /// nothing is above it.
  bool cut_to_ground(std::uint32_t f, const Face& ground) {
    const Face& face = env.faces[f];
    const int corner = f < tones.corner_first.size() ? tones.corner_first[f] : -1;
    scratch.clear();
    bool all_above = true, any_above = false;
    for (std::size_t k = 0; k < face.vertices.size(); ++k) {
      const dvec3& p = env.vertices[face.vertices[k]];
      const double d = glm::dot(ground.normal, p) - ground.offset;
      all_above = all_above && d >= 0.0;
      any_above = any_above || d > 0.0;
      scratch.push_back(
          {p, corner >= 0 ? tones.corner[static_cast<std::size_t>(corner) + k] : tones.face[f]});
    }
    if (!any_above) return false;
    if (!all_above) {
      // Sutherland–Hodgman against the ground plane, in ENU.
      poly.clear();
      const std::size_t n = scratch.size();
      for (std::size_t i = 0; i < n; ++i) {
        const ClipVertex& a = scratch[i];
        const ClipVertex& b = scratch[i + 1 < n ? i + 1 : 0];
        const double da = glm::dot(ground.normal, a.p) - ground.offset;
        const double db = glm::dot(ground.normal, b.p) - ground.offset;
        if (da >= 0) poly.push_back(a);
        if ((da >= 0) != (db >= 0)) poly.push_back(cut(a, da, b, db));
      }
      std::swap(poly, scratch);
      if (scratch.size() < 3) return false;
    }
    poly.clear();
    for (const ClipVertex& v : scratch) poly.push_back({to_station(camera, v.p), v.tone});
    return true;
  }

  void draw_face(std::uint32_t f, std::uint32_t o, const Object& object, ViewCluster& cluster,
                 View& view) {
    const Face& face = env.faces[f];
    if (glm::dot(face.normal, camera.position) - face.offset <= 0.0) {
      // A back face wholly under the ground counts as cut away by it.
      if (cluster.ground && !above_ground(face, *cluster.ground))
        ++view.stats.culled_outside;
      else
        ++view.stats.culled_back;
      return;
    }
    if (cluster.ground && !cut_to_ground(f, *cluster.ground)) {
      ++view.stats.culled_outside;
      return;
    }
    const int corner = f < tones.corner_first.size() ? tones.corner_first[f] : -1;
    if (!cluster.ground) {
      poly.clear();
      for (std::size_t k = 0; k < face.vertices.size(); ++k)
        poly.push_back(
            {to_station(camera, env.vertices[face.vertices[k]]),
             corner >= 0 ? tones.corner[static_cast<std::size_t>(corner) + k] : tones.face[f]});
    }
    // Planes that keep every corner leave the polygon as it is; at the first plane
    // that does not, a polygon wholly outside it is culled without clipping.
    // A cluster inside the view volume by a margin keeps every corner of its faces.
    std::size_t first_cut = std::size(clip_planes);
    bool outside = false;
    for (std::size_t k = 0;
         !cluster.inside && k < std::size(clip_planes) && first_cut == std::size(clip_planes);
         ++k) {
      std::size_t kept = 0;
      for (const ClipVertex& v : poly) kept += inside_plane(static_cast<int>(k), v.p, camera) >= 0;
      if (kept < poly.size()) first_cut = k, outside = kept == 0;
    }
    if (outside) poly.clear();
    for (std::size_t k = first_cut; k < std::size(clip_planes) && !outside; ++k) {
      clip(poly, clip_planes[k], camera, scratch);
      std::swap(poly, scratch);
      if (poly.size() < 3) break;
    }
    if (poly.size() < 3) {
      ++view.stats.culled_outside;
      return;
    }
    ProjectedPolygon& out = view.polygons.emplace_back();
    out.face = f;
    out.object = o;
    out.layer = object.layer;
    out.tone = tones.face[f];
    out.smooth = corner >= 0;
    for (const ClipVertex& v : poly) {
      ScreenVertex s = project(camera, v.p);
      s.tone = static_cast<float>(v.tone);
      out.corners.push_back(s);
      cluster.x0 = std::min(cluster.x0, s.x), cluster.x1 = std::max(cluster.x1, s.x);
      cluster.y0 = std::min(cluster.y0, s.y), cluster.y1 = std::max(cluster.y1, s.y);
      cluster.u0 = std::min(cluster.u0, v.p.x), cluster.u1 = std::max(cluster.u1, v.p.x);
    }
    out.normal = {glm::dot(face.normal, camera.axes[0]), glm::dot(face.normal, camera.axes[1]),
                  glm::dot(face.normal, camera.axes[2])};
    out.offset = face.offset - glm::dot(face.normal, camera.position);
    ++view.stats.kept;
  }

  /// Projects one cluster's faces (nearest object first), unless it lies outside the
  /// view volume or behind closed elements.
  bool draw_cluster(std::uint32_t ci, View& view, const CoverageQuery* coverage) {
    ViewCluster& cluster = clusters[ci];
    int side = known_side[ci];
    if (side == 0) side = box_test(camera, cluster.lo, cluster.hi);
    cluster.inside = side < 0;
    if (side > 0) {
      view.stats.culled_cluster += cluster_faces[ci];
      ++view.stats.culled_cluster_units;
      return false;
    }
    if (hidden(cluster.lo, cluster.hi, coverage)) {
      view.stats.occluded += cluster_faces[ci];
      ++view.stats.occluded_units;
      return false;
    }
    cluster.first_polygon = static_cast<std::uint32_t>(view.polygons.size());
    objects.assign(cluster.objects.begin(), cluster.objects.end());
    std::sort(objects.begin(), objects.end(), [&](std::uint32_t a, std::uint32_t b) {
      return glm::length(env.objects[a].centroid - camera.position) <
             glm::length(env.objects[b].centroid - camera.position);
    });
    for (std::uint32_t o : objects) {
      const Object& object = env.objects[o];
      if (options.min_object_pixels > 0.0 && object.layer != Layer::terrain) {
        const double radius = glm::length(object.bounds_max - object.bounds_min) / 2.0;
        const double distance =
            glm::length((object.bounds_max + object.bounds_min) / 2.0 - camera.position);
        if (distance > radius &&
            2.0 * radius / distance * pixels_per_tangent < options.min_object_pixels) {
          view.stats.dropped += static_cast<int>(object.face_count);
          ++view.stats.dropped_units;
          continue;
        }
      }
      if (const int t = tile_of_object[o]; t >= 0 && !env.terrain.empty()) {
        tile_faces(object, env.tiles[static_cast<std::size_t>(t)]);
        for (const auto& [key, f] : face_order) draw_face(f, o, object, cluster, view);
      } else {
        for (std::uint32_t f = object.first_face; f < object.first_face + object.face_count; ++f)
          draw_face(f, o, object, cluster, view);
      }
    }
    cluster.polygon_count =
        static_cast<std::uint32_t>(view.polygons.size()) - cluster.first_polygon;
    if (cluster.polygon_count == 0) return false;
    drawn.push_back(ci);
    return true;
  }

  /// Units of the clusters just drawn (`drawn`, in priority order): runs where the list
  /// cannot be trusted become one unit resolved by depth.
  void make_units(View& view) {
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    if (options.resolve_depth && drawn.size() > 1) {
      // Sweep over clusters sorted by their left screen edge.
      std::vector<std::size_t> by_x(drawn.size());
      std::iota(by_x.begin(), by_x.end(), std::size_t{0});
      std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) {
        return clusters[drawn[a]].x0 < clusters[drawn[b]].x0;
      });
      for (std::size_t i = 0; i < by_x.size(); ++i) {
        const ViewCluster& a = clusters[drawn[by_x[i]]];
        for (std::size_t j = i + 1; j < by_x.size(); ++j) {
          const ViewCluster& b = clusters[drawn[by_x[j]]];
          if (b.x0 > a.x1) break;
          if (b.y0 > a.y1 || a.y0 > b.y1) continue;
          const bool listed = unseparated.count({std::min(a.id, b.id), std::max(a.id, b.id)}) > 0;
          const bool depths_overlap = a.u0 <= b.u1 && b.u0 <= a.u1;
          // A leaf's solids (all solids, without the tree) are ordered only by distance;
          // without the tree, a solid sunk into the terrain is not wholly in front of it.
          const bool unordered = a.layer == Layer::solid && b.layer == Layer::solid &&
                                 (!tree || a.leaf == b.leaf) && depths_overlap;
          const bool sunk =
              !tree && depths_overlap &&
              ((a.sunk && b.layer == Layer::terrain) || (b.sunk && a.layer == Layer::terrain));
          if (listed || unordered || sunk)
            runs.push_back({std::min(by_x[i], by_x[j]), std::max(by_x[i], by_x[j])});
        }
      }
      // The runs found with the terrain, as places among the drawn clusters.
      for (const auto& [a, b] : depth_runs) {
        const auto lo = std::lower_bound(drawn_at.begin(), drawn_at.end(), a);
        const auto hi = std::upper_bound(drawn_at.begin(), drawn_at.end(), b);
        if (hi - lo > 1)
          runs.push_back({static_cast<std::size_t>(lo - drawn_at.begin()),
                          static_cast<std::size_t>(hi - drawn_at.begin()) - 1});
      }
      std::sort(runs.begin(), runs.end());
      std::vector<std::pair<std::size_t, std::size_t>> merged;
      for (const auto& r : runs) {
        if (!merged.empty() && r.first <= merged.back().second)
          merged.back().second = std::max(merged.back().second, r.second);
        else
          merged.push_back(r);
      }
      runs = std::move(merged);
    }
    std::size_t next_run = 0;
    for (std::size_t k = 0; k < drawn.size(); ++k) {
      const ViewCluster& c = clusters[drawn[k]];
      if (next_run < runs.size() && runs[next_run].first == k) {
        const ViewCluster& last = clusters[drawn[runs[next_run].second]];
        view.units.push_back(
            {c.first_polygon, last.first_polygon + last.polygon_count - c.first_polygon, true});
        ++view.stats.depth_units;
        k = runs[next_run++].second;
        continue;
      }
      view.units.push_back({c.first_polygon, c.polygon_count, false});
    }
    drawn.clear();
    drawn_at.clear();
  }

  bool next(View& view, const CoverageQuery* coverage) {
    if (!stats_added) {
      stats_added = true;
      view.stats.culled_cluster += tree_stats.culled_cluster;
      view.stats.culled_cluster_units += tree_stats.culled_cluster_units;
    }
    while (next_step < steps.size()) {
      const auto [first, end] = steps[next_step++];
      for (std::size_t i = first; i < end; ++i)
        if (draw_cluster(list[i], view, coverage)) drawn_at.push_back(i);
      if (drawn.empty()) continue;
      make_units(view);
      return true;
    }
    return false;
  }
};

ViewBuilder::ViewBuilder(const Environment& env, const SceneTones& tones, const Camera& camera,
                         const ViewOptions& options)
    : impl_(std::make_unique<Impl>(env, tones, camera, options)) {}
ViewBuilder::~ViewBuilder() = default;

bool ViewBuilder::next(View& view, const CoverageQuery* coverage) {
  return impl_->next(view, coverage);
}

View build_view(const Environment& env, const SceneTones& tones, const Camera& camera,
                const ViewOptions& options) {
  View view;
  view.stats.faces = static_cast<int>(env.faces.size());
  ViewBuilder builder(env, tones, camera, options);
  while (builder.next(view, nullptr)) {
  }
  return view;
}

View build_view(const Environment& env, const std::vector<float>& face_tones, const Camera& camera,
                const ViewOptions& options) {
  SceneTones tones;
  tones.face = face_tones;
  tones.corner_first.assign(face_tones.size(), -1);
  return build_view(env, tones, camera, options);
}

}  // namespace aeoss
