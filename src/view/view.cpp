#include "view/view.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <set>
#include <tuple>

namespace aeoss {

dvec3 to_station(const Camera& camera, const dvec3& enu) {
  const dvec3 d = enu - camera.position;
  return {glm::dot(d, camera.axes[0]), glm::dot(d, camera.axes[1]), glm::dot(d, camera.axes[2])};
}

ScreenVertex project(const Camera& c, const dvec3& p) {
  return {(p.y / p.x / c.tan_half_h + 1.0) * c.width / 2.0,
          (1.0 - p.z / p.x / c.tan_half_v) * c.height / 2.0, 0.0f};
}

namespace {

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

/// True when the box [lo, hi] (ENU) lies wholly outside one plane of the view volume.
bool box_outside(const Camera& camera, const dvec3& lo, const dvec3& hi) {
  dvec3 corners[8];
  for (int i = 0; i < 8; ++i)
    corners[i] = to_station(camera, {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  for (ClipPlane plane : clip_planes) {
    bool all_out = true;
    for (const dvec3& c : corners) all_out = all_out && plane(c, camera) < 0.0;
    if (all_out) return true;
  }
  return false;
}

/// The clusters the view orders; an environment without clusters has one per object.
struct ViewCluster {
  std::uint32_t id = 0;
  Layer layer = Layer::solid;
  std::vector<std::uint32_t> objects;
  dvec3 lo{0.0}, hi{0.0}, centroid{0.0};
  long rank = std::numeric_limits<long>::max();  ///< position in the tree's order
  bool sunk = false;  ///< a solid whose base lies below the terrain somewhere under it
  int leaf = -1;                                 ///< tree node that holds it
  double distance = 0.0;
  // Filled while drawing:
  std::uint32_t first_polygon = 0, polygon_count = 0;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, u0 = 1e300, u1 = -1e300;
};

std::vector<ViewCluster> view_clusters(const Environment& env, const Camera& camera) {
  std::vector<ViewCluster> out;
  if (env.clusters.empty()) {
    for (std::uint32_t o = 0; o < env.objects.size(); ++o) {
      const Object& obj = env.objects[o];
      out.push_back({o, obj.layer, {o}, obj.bounds_min, obj.bounds_max, obj.centroid});
    }
  } else {
    for (std::uint32_t c = 0; c < env.clusters.size(); ++c) {
      const Cluster& cl = env.clusters[c];
      out.push_back({c, cl.layer, cl.objects, cl.bounds_min, cl.bounds_max, cl.centroid});
    }
  }
  for (ViewCluster& c : out) {
    c.distance = glm::length(c.centroid - camera.position);
    if (c.layer == Layer::solid && !env.terrain.empty()) {
      // Terrain heights at the footprint's corners and centre against the base.
      const double base = c.lo.z + 0.01;
      for (const dvec2& p : {dvec2(c.lo.x, c.lo.y), dvec2(c.hi.x, c.lo.y), dvec2(c.lo.x, c.hi.y),
                             dvec2(c.hi.x, c.hi.y), (dvec2(c.lo) + dvec2(c.hi)) / 2.0})
        c.sunk = c.sunk || env.terrain.height_at(p.x, p.y) > base;
    }
  }
  return out;
}

/// Ranks clusters in the tree's order for this viewpoint: the subtree on the sensor's
/// side of each plane first; a node's own clusters (straddling its plane) between.
void rank_by_tree(const Environment& env, const dvec3& eye, std::vector<ViewCluster>& clusters) {
  long next = 0;
  auto visit = [&](auto&& self, std::int32_t node) -> void {
    if (node < 0 || static_cast<std::size_t>(node) >= env.priority.size()) return;
    const PriorityNode& n = env.priority[static_cast<std::size_t>(node)];
    const bool front = glm::dot(n.normal, eye) > n.offset;
    if (!n.is_leaf()) self(self, front ? n.front : n.back);
    std::vector<std::uint32_t> own = n.clusters;
    std::sort(own.begin(), own.end(), [&](std::uint32_t a, std::uint32_t b) {
      return clusters[a].distance < clusters[b].distance;
    });
    for (std::uint32_t c : own) {
      if (c >= clusters.size()) continue;
      clusters[c].rank = next++;
      clusters[c].leaf = node;
    }
    if (!n.is_leaf()) self(self, front ? n.back : n.front);
  };
  visit(visit, 0);
}

}  // namespace

View build_view(const Environment& env, const SceneTones& tones, const Camera& camera,
                const ViewOptions& options) {
  View view;
  view.stats.faces = static_cast<int>(env.faces.size());

  std::vector<ViewCluster> clusters = view_clusters(env, camera);
  const bool tree = options.priority_tree && !env.priority.empty() && !env.clusters.empty();
  if (tree) rank_by_tree(env, camera.position, clusters);
  std::vector<std::uint32_t> order(clusters.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const ViewCluster &p = clusters[a], &q = clusters[b];
    return std::tie(p.layer, p.rank, p.distance) < std::tie(q.layer, q.rank, q.distance);
  });

  // Elements per unit of tangent, for projected sizes.
  const double pixels_per_tangent = camera.width / (2.0 * camera.tan_half_h);
  std::vector<ClipVertex> poly, scratch;
  std::vector<std::uint32_t> objects;
  std::vector<std::uint32_t> drawn;  // clusters with polygons, in priority order
  for (std::uint32_t ci : order) {
    ViewCluster& cluster = clusters[ci];
    int cluster_faces = 0;
    for (std::uint32_t o : cluster.objects) cluster_faces += static_cast<int>(env.objects[o].face_count);
    if (box_outside(camera, cluster.lo, cluster.hi)) {
      view.stats.culled_cluster += cluster_faces;
      continue;
    }
    cluster.first_polygon = static_cast<std::uint32_t>(view.polygons.size());
    objects = cluster.objects;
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
          continue;
        }
      }
      for (std::uint32_t f = object.first_face; f < object.first_face + object.face_count; ++f) {
        const Face& face = env.faces[f];
        if (glm::dot(face.normal, camera.position) - face.offset <= 0.0) {
          ++view.stats.culled_back;
          continue;
        }
        const int corner = f < tones.corner_first.size() ? tones.corner_first[f] : -1;
        poly.clear();
        for (std::size_t k = 0; k < face.vertices.size(); ++k)
          poly.push_back({to_station(camera, env.vertices[face.vertices[k]]),
                          corner >= 0 ? tones.corner[static_cast<std::size_t>(corner) + k]
                                      : tones.face[f]});
        // Planes that keep every corner leave the polygon as it is; at the first plane
        // that does not, a polygon wholly outside it is culled without clipping.
        std::size_t first_cut = std::size(clip_planes);
        bool outside = false;
        for (std::size_t k = 0; k < std::size(clip_planes) && first_cut == std::size(clip_planes); ++k) {
          std::size_t kept = 0;
          for (const ClipVertex& v : poly) kept += clip_planes[k](v.p, camera) >= 0;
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
          continue;
        }
        ProjectedPolygon out;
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
        view.polygons.push_back(std::move(out));
        ++view.stats.kept;
      }
    }
    cluster.polygon_count = static_cast<std::uint32_t>(view.polygons.size()) - cluster.first_polygon;
    if (cluster.polygon_count > 0) drawn.push_back(ci);
  }

  // Runs of the list that need depth resolution: [first, last] positions in `drawn`.
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  if (options.resolve_depth && drawn.size() > 1) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> unseparated;
    if (!env.clusters.empty())
      for (const UnseparatedPair& p : env.unseparated)
        unseparated.insert({std::min(p.a, p.b), std::max(p.a, p.b)});
    // Sweep over clusters sorted by their left screen edge.
    std::vector<std::size_t> by_x(drawn.size());
    std::iota(by_x.begin(), by_x.end(), std::size_t{0});
    std::sort(by_x.begin(), by_x.end(),
              [&](std::size_t a, std::size_t b) { return clusters[drawn[a]].x0 < clusters[drawn[b]].x0; });
    for (std::size_t i = 0; i < by_x.size(); ++i) {
      const ViewCluster& a = clusters[drawn[by_x[i]]];
      for (std::size_t j = i + 1; j < by_x.size(); ++j) {
        const ViewCluster& b = clusters[drawn[by_x[j]]];
        if (b.x0 > a.x1) break;
        if (b.y0 > a.y1 || a.y0 > b.y1) continue;
        const bool listed = unseparated.count({std::min(a.id, b.id), std::max(a.id, b.id)}) > 0;
        const bool depths_overlap = a.u0 <= b.u1 && b.u0 <= a.u1;
        const bool unordered = a.layer == Layer::solid && b.layer == Layer::solid &&
                               (!tree || a.leaf == b.leaf) && depths_overlap;
        // A solid sunk into the terrain (its base below the ground somewhere under it)
        // is not wholly in front of the terrain: the layers do not order them.
        const bool sunk = depths_overlap && ((a.sunk && b.layer == Layer::terrain) ||
                                             (b.sunk && a.layer == Layer::terrain));
        if (listed || unordered || sunk)
          runs.push_back({std::min(by_x[i], by_x[j]), std::max(by_x[i], by_x[j])});
      }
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
      view.units.push_back({c.first_polygon, last.first_polygon + last.polygon_count - c.first_polygon, true});
      ++view.stats.depth_units;
      k = runs[next_run++].second;
      continue;
    }
    view.units.push_back({c.first_polygon, c.polygon_count, false});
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
