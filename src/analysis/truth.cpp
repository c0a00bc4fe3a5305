#include "analysis/truth.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>

#include "analysis/json_text.hpp"
#include "scan/scan.hpp"
#include "view/view.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace aeoss {

namespace {

std::string base_name(const std::string& part) { return part.substr(0, part.find('#')); }

/// The items' values grouped by their keys (0 … keys − 1), by counting: the values of the
/// items of key k are values[first[k]] … values[first[k + 1] − 1], in the items' order.
template <class Item, class Key, class Value, class Index, class T>
void group_by_key(const std::vector<Item>& items, std::size_t keys, Key key, Value value,
                  std::vector<Index>& first, std::vector<T>& values) {
  first.assign(keys + 1, 0);
  for (const Item& item : items) ++first[key(item) + 1];
  for (std::size_t k = 0; k < keys; ++k) first[k + 1] += first[k];
  values.resize(items.size());
  thread_local std::vector<Index> fill;
  fill.assign(first.begin(), first.end() - 1);
  for (const Item& item : items) values[fill[key(item)]++] = value(item);
}

/// The first index from x (below n) whose face is not in [first, first + count).
int run_end(const unsigned* faces, int x, int n, unsigned first, unsigned count) {
#if defined(__SSE2__)
  // Unsigned f − first < count, as a signed comparison of both sides less 2^31.
  const __m128i bias = _mm_set1_epi32(std::numeric_limits<int>::min());
  const __m128i lo = _mm_set1_epi32(static_cast<int>(first));
  const __m128i limit = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(count)), bias);
  for (; x + 4 <= n; x += 4) {
    const __m128i f = _mm_loadu_si128(reinterpret_cast<const __m128i*>(faces + x));
    const __m128i inside = _mm_cmplt_epi32(_mm_xor_si128(_mm_sub_epi32(f, lo), bias), limit);
    const int mask = _mm_movemask_epi8(inside);
    if (mask != 0xffff) return x + std::countr_zero(static_cast<unsigned>(~mask)) / 4;
  }
#endif
  while (x < n && faces[x] - first < count) ++x;
  return x;
}

/// The least of n ≥ 1 ranges (never NaN, so the order of comparison does not matter).
float least(const float* d, int n) {
  int k = 0;
  float m = d[0];
#if defined(__SSE2__)
  if (n >= 4) {
    __m128 v = _mm_loadu_ps(d);
    for (k = 4; k + 4 <= n; k += 4) v = _mm_min_ps(v, _mm_loadu_ps(d + k));
    alignas(16) float lanes[4];
    _mm_store_ps(lanes, v);
    m = std::min(std::min(lanes[0], lanes[1]), std::min(lanes[2], lanes[3]));
  }
#endif
  for (; k < n; ++k) m = std::min(m, d[k]);
  return m;
}

double cross(const dvec2& a, const dvec2& b) { return a.x * b.y - a.y * b.x; }

double signed_area(const std::vector<dvec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

const char* layer_name(Layer l) {
  switch (l) {
    case Layer::solid:
      return "solid";
    case Layer::decal:
      return "decal";
    case Layer::terrain:
      return "terrain";
  }
  return "?";
}

}  // namespace

TruthLegend make_legend(const Environment& env) {
  TruthLegend legend;
  std::map<std::string, std::uint32_t> by_name;
  std::map<std::string, std::uint32_t> class_ids;
  legend.id_of_part.resize(env.objects.size());
  for (std::size_t i = 0; i < env.objects.size(); ++i) {
    const Object& part = env.objects[i];
    const std::string name = base_name(part.name);
    auto [it, added] = by_name.emplace(name, static_cast<std::uint32_t>(legend.objects.size() + 1));
    if (added) {
      TruthObject o;
      o.id = it->second;
      o.name = name;
      o.category = part.layer == Layer::terrain ? "terrain"
                   : part.category.empty()      ? "object"
                                                : part.category;
      auto [c, new_class] =
          class_ids.emplace(o.category, static_cast<std::uint32_t>(legend.classes.size() + 1));
      if (new_class) legend.classes.push_back(o.category);
      o.class_id = c->second;
      o.layer = part.layer;
      o.bounds_min = part.bounds_min;
      o.bounds_max = part.bounds_max;
      legend.objects.push_back(o);
    }
    TruthObject& o = legend.objects[it->second - 1];
    o.parts.push_back(static_cast<std::uint32_t>(i));
    o.bounds_min = glm::min(o.bounds_min, part.bounds_min);
    o.bounds_max = glm::max(o.bounds_max, part.bounds_max);
    legend.id_of_part[i] = it->second;
  }
  legend.convex_part = closed_convex_parts(env);
  return legend;
}

nlohmann::json legend_json(const TruthLegend& legend) {
  nlohmann::json objects = nlohmann::json::array(), classes = nlohmann::json::array();
  for (const TruthObject& o : legend.objects)
    objects.push_back({{"id", o.id},
                       {"name", o.name},
                       {"class", o.category},
                       {"class_id", o.class_id},
                       {"layer", layer_name(o.layer)}});
  for (std::size_t c = 0; c < legend.classes.size(); ++c)
    classes.push_back({{"id", c + 1}, {"name", legend.classes[c]}});
  return {{"objects", objects}, {"classes", classes}, {"none", 0}};
}

std::vector<double> part_coverage(const VideoAssembler& vas, const View& view,
                                  std::size_t object_count) {
  std::vector<double> coverage(object_count, 0.0);
  for (const Span& s : vas.spans)
    coverage[view.polygons[s.polygon].object] +=
        static_cast<double>(s.count) * static_cast<double>(s.coverage);
  return coverage;
}

double union_area(const std::vector<std::vector<dvec2>>& input) {
  // Counter-clockwise (positive area) copies with their bounds; degenerate ones dropped.
  // Their corners, and each edge's line as unit inward normal n and offset (n·x − offset
  // is the signed distance of x from the line, positive inside; none for a zero-length
  // edge), lie in arrays shared by all, kept per thread: a frame's footprints are many
  // calls of a few small polygons each.
  struct Poly {
    std::size_t first, size;    ///< its corners point[first, first + size)
    std::size_t planes, sides;  ///< its edges' lines normal[planes, planes + sides), but
                                ///< those of zero length (no line)
    dvec2 lo, hi;
  };
  thread_local std::vector<Poly> polys;
  thread_local std::vector<dvec2> point, normal;
  thread_local std::vector<double> offset;
  polys.clear(), point.clear(), normal.clear(), offset.clear();
  for (const auto& p : input) {
    if (p.size() < 3) continue;
    const double a = signed_area(p);
    if (!(std::abs(a) > 0.0)) continue;
    Poly q{point.size(), p.size(), normal.size(), 0, {}, {}};
    if (a < 0.0)
      point.insert(point.end(), p.rbegin(), p.rend());
    else
      point.insert(point.end(), p.begin(), p.end());
    for (std::size_t k = 0; k < q.size; ++k) {
      const dvec2 c = point[q.first + k], g = point[q.first + (k + 1) % q.size] - c;
      const double length = std::sqrt(g.x * g.x + g.y * g.y);
      const dvec2 n = length > 0.0 ? dvec2(-g.y, g.x) / length : dvec2(0.0);
      if (n.x == 0.0 && n.y == 0.0) continue;
      normal.push_back(n);
      offset.push_back(glm::dot(n, c));
      ++q.sides;
    }
    q.lo = q.hi = point[q.first];
    for (std::size_t k = 0; k < q.size; ++k) {
      q.lo = glm::min(q.lo, point[q.first + k]);
      q.hi = glm::max(q.hi, point[q.first + k]);
    }
    polys.push_back(q);
  }
  // Distances below this (pixels) are rounding: points on a line, edges on one line.
  constexpr double tolerance = 1e-7;
  // Each polygon's neighbours: the others whose bounds meet its own, widened by the
  // tolerance (an edge's candidates are among its polygon's neighbours), found by a sweep
  // over the bounds ordered by their left side. As offsets into one list (`near_first`).
  struct Bounds {
    double lo_x, hi_x, lo_y, hi_y;
    std::uint32_t index;
  };
  thread_local std::vector<Bounds> by_left;
  by_left.clear();
  for (std::size_t i = 0; i < polys.size(); ++i)
    by_left.push_back({polys[i].lo.x, polys[i].hi.x, polys[i].lo.y, polys[i].hi.y,
                       static_cast<std::uint32_t>(i)});
  std::sort(by_left.begin(), by_left.end(), [](const Bounds& l, const Bounds& r) {
    return l.lo_x < r.lo_x || (l.lo_x == r.lo_x && l.index < r.index);
  });
  thread_local std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  pairs.clear();
  for (std::size_t c = 0; c < by_left.size(); ++c) {
    const Bounds& l = by_left[c];
    for (std::size_t k = c + 1; k < by_left.size() && by_left[k].lo_x <= l.hi_x + tolerance; ++k) {
      const Bounds& r = by_left[k];
      if (r.hi_y < l.lo_y - tolerance || r.lo_y > l.hi_y + tolerance) continue;
      pairs.emplace_back(l.index, r.index);
      pairs.emplace_back(r.index, l.index);
    }
  }
  thread_local std::vector<std::size_t> near_first;
  thread_local std::vector<std::uint32_t> near;
  using Pair = std::pair<std::uint32_t, std::uint32_t>;
  group_by_key(
      pairs, polys.size(), [](const Pair& p) { return p.first; },
      [](const Pair& p) { return p.second; }, near_first, near);
  // An edge another polygon has reversed (the same two corners, as adjacent faces of a
  // solid share them) lies inside that polygon, on its boundary, on the other side: the
  // loop below would find it covered and add nothing for it. Such edges are found at
  // once by sorting, and passed over (of a solid's front faces, every edge but the
  // silhouette's).
  struct Directed {
    double x0, y0, x1, y1;  ///< the lesser corner first
    bool forward;           ///< the edge runs from (x0, y0) to (x1, y1)
    std::uint32_t poly, edge;
  };
  // (A polygon's edge e is edge q.first + e of all: the one from its corner e.)
  thread_local std::vector<Directed> directed;
  directed.clear();
  for (std::size_t qi = 0; qi < polys.size(); ++qi) {
    const Poly& q = polys[qi];
    for (std::size_t e = 0; e < q.size; ++e) {
      dvec2 a = point[q.first + e], b = point[q.first + (e + 1) % q.size];
      const bool forward = a.x < b.x || (a.x == b.x && a.y < b.y);
      if (!forward) std::swap(a, b);
      directed.push_back({a.x, a.y, b.x, b.y, forward, static_cast<std::uint32_t>(qi),
                          static_cast<std::uint32_t>(e)});
    }
  }
  thread_local std::vector<char> shared;
  shared.assign(directed.size(), 0);
  auto corners = [](const Directed& d) { return std::tie(d.x0, d.y0, d.x1, d.y1); };
  std::sort(directed.begin(), directed.end(),
            [&](const Directed& l, const Directed& r) { return corners(l) < corners(r); });
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i;
    bool forward = false, backward = false;
    for (; j < directed.size() && corners(directed[j]) == corners(directed[i]); ++j)
      (directed[j].forward ? forward : backward) = true;
    if (forward && backward)
      for (std::size_t k = i; k < j; ++k)
        shared[polys[directed[k].poly].first + directed[k].edge] = 1;
    i = j;
  }
  double area2 = 0.0;
  thread_local std::vector<std::pair<double, double>> covered;
  // (Plain pointers in the loops: the vectors are not reread after every store.)
  const dvec2* const normals = normal.data();
  const double* const offsets = offset.data();
  for (std::size_t qi = 0; qi < polys.size(); ++qi) {
    const Poly& q = polys[qi];
    for (std::size_t e = 0; e < q.size; ++e) {
      if (shared[q.first + e]) continue;
      const dvec2 a = point[q.first + e], b = point[q.first + (e + 1) % q.size];
      const dvec2 d = b - a;
      if (d.x == 0.0 && d.y == 0.0) continue;
      const dvec2 lo = glm::min(a, b) - tolerance, hi = glm::max(a, b) + tolerance;
      covered.clear();
      for (std::size_t c = near_first[qi]; c < near_first[qi + 1]; ++c) {
        const std::uint32_t pj = near[c];
        const Poly& p = polys[pj];
        if (p.hi.x < lo.x || p.lo.x > hi.x || p.hi.y < lo.y || p.lo.y > hi.y) continue;
        // The part of a + t·d, t in [0, 1], inside p (closed), half plane by half plane.
        double t0 = 0.0, t1 = 1.0;
        for (std::size_t k = p.planes; k < p.planes + p.sides && t0 < t1; ++k) {
          const dvec2 n = normals[k];
          // Signed distances of a and b from the edge's line, positive inside.
          const double fa = glm::dot(n, a) - offsets[k], fb = glm::dot(n, b) - offsets[k];
          if (std::abs(fa) <= tolerance && std::abs(fb) <= tolerance) {
            // On this edge's line: opposite directions put the two polygons on opposite
            // sides (inside the union); the same direction on one side, and the edge
            // then counts once, for the polygon listed first. The edge's direction is
            // the normal turned clockwise: (n.y, −n.x).
            const bool same_direction = n.y * d.x - n.x * d.y > 0.0;
            if (same_direction && pj > qi) t1 = t0;
            continue;
          }
          if (fa >= 0.0 && fb >= 0.0) continue;
          if (fa < 0.0 && fb < 0.0) {
            t1 = t0;
            break;
          }
          const double t = fa / (fa - fb);
          if (fa < 0.0)
            t0 = std::max(t0, t);
          else
            t1 = std::min(t1, t);
        }
        if (t1 > t0) covered.emplace_back(t0, t1);
      }
      std::sort(covered.begin(), covered.end());
      double at = 0.0;
      auto add = [&](double s0, double s1) {
        if (s1 <= s0) return;
        area2 += cross(a + d * s0, a + d * s1);
      };
      for (const auto& [c0, c1] : covered) {
        add(at, c0);
        at = std::max(at, c1);
      }
      add(at, 1.0);
    }
  }
  return 0.5 * area2;
}

namespace {

/// Whether an object's faces bound a convex solid: its edges in pairs, each run both ways
/// (corners shared by index), and every corner on or behind every face's plane (within
/// a micrometre). Terrain and objects of more than 512 faces are not tested (the test is
/// quadratic in the faces): false.
bool closed_convex(const Environment& env, const Object& o) {
  if (o.layer == Layer::terrain || o.face_count < 4 || o.face_count > 512) return false;
  thread_local std::vector<std::pair<std::uint64_t, bool>> edges;
  edges.clear();
  for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count; ++f) {
    const std::vector<std::uint32_t>& c = env.faces[f].vertices;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c[k], b = c[(k + 1) % c.size()];
      edges.emplace_back(std::uint64_t{std::min(a, b)} << 32 | std::max(a, b), a < b);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t k = 0; k < edges.size(); k += 2)
    if (k + 1 == edges.size() || edges[k].first != edges[k + 1].first || edges[k].second ||
        !edges[k + 1].second)
      return false;
  constexpr double slack = 1e-6;  // metres
  for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count; ++f) {
    const Face& face = env.faces[f];
    for (std::uint32_t g = o.first_face; g < o.first_face + o.face_count; ++g)
      for (std::uint32_t vi : env.faces[g].vertices)
        if (glm::dot(face.normal, env.vertices[vi]) > face.offset + slack) return false;
  }
  return true;
}

/// The convex hull of points, counter-clockwise (Andrew's monotone chain), without
/// collinear corners.
std::vector<dvec2> convex_hull(std::vector<dvec2>& p) {
  std::sort(p.begin(), p.end(),
            [](const dvec2& a, const dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<dvec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

}  // namespace

std::vector<char> closed_convex_parts(const Environment& env) {
  std::vector<char> convex(env.objects.size());
  for (std::size_t i = 0; i < env.objects.size(); ++i)
    convex[i] = closed_convex(env, env.objects[i]) ? 1 : 0;
  return convex;
}

Footprint footprint(const Environment& env, const std::vector<std::uint32_t>& parts,
                    const Camera& camera, const std::vector<char>* convex) {
  Footprint out;
  const double th = camera.tan_half_h, tv = camera.tan_half_v;
  const double width = camera.width, height = camera.height;
  auto station = [&](std::uint32_t vi) { return to_station(camera, env.vertices[vi]); };
  auto outside = [&](const dvec3& p) {
    return std::abs(p.y) > p.x * th * (1.0 + 1e-12) || std::abs(p.z) > p.x * tv * (1.0 + 1e-12);
  };
  auto to_screen = [&](const dvec3& p) {
    return dvec2{(p.y / p.x / th + 1.0) * camera.width / 2.0,
                 (1.0 - p.z / p.x / tv) * camera.height / 2.0};
  };
  // Scratch kept per thread: a frame's footprints are many small polygons.
  thread_local std::vector<std::uint32_t> ids;  // a convex part's distinct corners
  thread_local std::vector<dvec3> corners, clipped;
  thread_local std::vector<dvec2> projected, screen_clipped;
  // The window's four sides, as clip_half_space takes them; a polygon inside all four
  // is what clipping it would give.
  const auto left = [](const dvec2& p) { return p.x; };
  const auto right = [&](const dvec2& p) { return width - p.x; };
  const auto top = [](const dvec2& p) { return p.y; };
  const auto bottom = [&](const dvec2& p) { return height - p.y; };
  for (std::uint32_t part : parts) {
    const Object& o = env.objects[part];
    // A convex solid wholly before the near plane projects to the hull of its corners,
    // which its front faces tile: one polygon for the union instead of one per face.
    if (convex ? (*convex)[part] != 0 : closed_convex(env, o)) {
      ids.clear();
      for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count; ++f)
        ids.insert(ids.end(), env.faces[f].vertices.begin(), env.faces[f].vertices.end());
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      corners.clear();
      bool in_front = true;
      for (std::uint32_t vi : ids) {
        corners.push_back(station(vi));
        if (!(corners.back().x >= camera.near)) {
          in_front = false;
          break;
        }
      }
      if (in_front) {
        // Cut by the window: a corner of a front face outside it.
        for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count && !out.truncated;
             ++f) {
          const Face& face = env.faces[f];
          if (!(glm::dot(face.normal, camera.position) > face.offset)) continue;
          for (std::uint32_t vi : face.vertices) {
            const auto at = std::lower_bound(ids.begin(), ids.end(), vi) - ids.begin();
            if (outside(corners[static_cast<std::size_t>(at)])) out.truncated = true;
          }
        }
        projected.clear();
        for (const dvec3& p : corners) projected.push_back(to_screen(p));
        std::vector<dvec2> s = convex_hull(projected);
        if (!std::all_of(s.begin(), s.end(), [&](const dvec2& p) {
              return left(p) >= 0.0 && right(p) >= 0.0 && top(p) >= 0.0 && bottom(p) >= 0.0;
            })) {
          clip_half_space(s, left, screen_clipped);
          clip_half_space(screen_clipped, right, s);
          clip_half_space(s, top, screen_clipped);
          clip_half_space(screen_clipped, bottom, s);
        }
        if (s.size() >= 3) out.polygons.push_back(std::move(s));
        continue;
      }
    }
    for (std::uint32_t f = o.first_face; f < o.first_face + o.face_count; ++f) {
      const Face& face = env.faces[f];
      // Front faces only: the sensor on the outward side of the face's plane.
      if (!(glm::dot(face.normal, camera.position) > face.offset)) continue;
      corners.clear();
      for (std::uint32_t vi : face.vertices) corners.push_back(station(vi));
      // Station point coordinates (u, v, w): near plane, then the four window planes.
      clip_half_space(
          corners, [&](const dvec3& p) { return p.x - camera.near; }, clipped);
      if (clipped.size() < 3) continue;
      if (std::any_of(corners.begin(), corners.end(),
                      [&](const dvec3& p) { return p.x < camera.near; }))
        out.truncated = true;  // partly behind the near plane
      for (const dvec3& p : clipped)
        if (outside(p)) out.truncated = true;
      clip_half_space(
          clipped, [&](const dvec3& p) { return p.x * th - p.y; }, corners);
      clip_half_space(
          corners, [&](const dvec3& p) { return p.x * th + p.y; }, clipped);
      clip_half_space(
          clipped, [&](const dvec3& p) { return p.x * tv - p.z; }, corners);
      clip_half_space(
          corners, [&](const dvec3& p) { return p.x * tv + p.z; }, clipped);
      if (clipped.size() < 3) continue;
      std::vector<dvec2> screen;
      screen.reserve(clipped.size());
      for (const dvec3& p : clipped) screen.push_back(to_screen(p));
      out.polygons.push_back(std::move(screen));
    }
  }
  out.pixels = union_area(out.polygons);
  return out;
}

namespace {
/// COCO RLE counts written change by change, in column-major order, of an image of
/// `width` × `height` whose inside elements all lie in the box [x0, x1] × [y0, y1]: the
/// walk visits the box's columns in order, `column` at the start of each, `change` where
/// an element differs from the one before it in the walk, `finish` after the last.
class RleWriter {
 public:
  RleWriter(int width, int height, int x0, int x1, int y0, int y1)
      : h_(static_cast<std::uint64_t>(height)),
        size_(static_cast<std::uint64_t>(width) * h_),
        x0_(x0),
        x1_(x1),
        y0_(y0),
        y1_(y1),
        gap_(y1 + 1 < height || y0 > 0) {}
  [[nodiscard]] bool inside() const { return inside_; }
  void column(int x) {
    // The elements between the box's columns (below it, then above it) are outside.
    if (inside_ && x > x0_ && gap_) change(x - 1, y1_ + 1);
  }
  void change(int x, int y) {
    const std::uint64_t p = static_cast<std::uint64_t>(x) * h_ + static_cast<std::uint64_t>(y);
    counts_.push_back(static_cast<std::uint32_t>(p - run_start_));
    run_start_ = p;
    inside_ = !inside_;
  }
  std::vector<std::uint32_t> finish() {
    const std::uint64_t after =
        static_cast<std::uint64_t>(x1_) * h_ + static_cast<std::uint64_t>(y1_ + 1);
    if (inside_ && after < size_) change(x1_, y1_ + 1);
    counts_.push_back(static_cast<std::uint32_t>(size_ - run_start_));
    return std::move(counts_);
  }

 private:
  std::uint64_t h_, size_;
  int x0_, x1_, y0_, y1_;
  bool gap_;
  std::uint64_t run_start_ = 0;
  bool inside_ = false;
  std::vector<std::uint32_t> counts_;
};

/// COCO RLE of the elements within the box [x0, x1] × [y0, y1] (which holds all that
/// are inside) for which inside(x, y), column by column.
template <class Inside>
std::vector<std::uint32_t> rle_in_box(int width, int height, int x0, int x1, int y0, int y1,
                                      Inside inside_at) {
  RleWriter rle(width, height, x0, x1, y0, y1);
  for (int x = x0; x <= x1; ++x) {
    rle.column(x);
    for (int y = y0; y <= y1; ++y)
      if (inside_at(x, y) != rle.inside()) rle.change(x, y);
  }
  return rle.finish();
}

/// COCO RLE of object `id` from the ids' runs, within the box [x0, x1] × [y0, y1] that
/// holds its elements, without visiting the box element by element: what a column walk
/// needs is, per column, whether its first element is inside and the lines where the
/// element differs from the one above it. Those are where the object's intervals on a
/// line and on the line above differ (their symmetric difference), found by merging the
/// two lines' interval ends; they are put in column order by counting, each column's in
/// line order. Then the same walk as rle_in_box's, change by change.
std::vector<std::uint32_t> rle_of_runs(const IdRuns& ids, std::uint32_t id, int x0, int x1, int y0,
                                       int y1) {
  const auto bw = static_cast<std::size_t>(x1 - x0 + 1);
  thread_local std::vector<int> above, below;  // a line's interval ends: a0, b0, a1, b1, …
  thread_local std::vector<std::pair<int, int>> changes;  // (x, y)
  thread_local std::vector<char> top;                     // per column: its element y0 inside
  thread_local std::vector<std::uint32_t> start;          // per column: its first change
  thread_local std::vector<int> change_y;                 // the changes' lines, by column
  auto ends = [&](int y, std::vector<int>& out) {
    out.clear();
    for (std::size_t r = ids.line[static_cast<std::size_t>(y)];
         r < ids.line[static_cast<std::size_t>(y) + 1]; ++r) {
      // (Two intervals that touch give one end twice, passed twice: no change.)
      if (ids.runs[r].object == id) out.push_back(ids.runs[r].first), out.push_back(ids.end(y, r));
    }
  };
  ends(y0, above);
  top.assign(bw, 0);
  for (std::size_t k = 0; k < above.size(); k += 2)
    std::fill(top.begin() + (above[k] - x0), top.begin() + (above[k + 1] - x0), 1);
  changes.clear();
  for (int y = y0 + 1; y <= y1; ++y) {
    ends(y, below);
    // Inside one line and not the other: an odd count of ends passed on the two lines.
    std::size_t i = 0, j = 0;
    bool odd = false;
    int from = 0;
    while (i < above.size() || j < below.size()) {
      int x;
      if (j == below.size() || (i < above.size() && above[i] < below[j])) {
        x = above[i++];
      } else if (i == above.size() || below[j] < above[i]) {
        x = below[j++];
      } else {  // an end of both lines: the count stays even or odd
        ++i, ++j;
        continue;
      }
      if (odd)
        for (int t = from; t < x; ++t) changes.emplace_back(t, y);
      from = x;
      odd = !odd;
    }
    std::swap(above, below);
  }
  using Change = std::pair<int, int>;
  group_by_key(
      changes, bw, [&](const Change& c) { return static_cast<std::size_t>(c.first - x0); },
      [](const Change& c) { return c.second; }, start, change_y);
  RleWriter rle(ids.width, ids.height, x0, x1, y0, y1);
  for (int x = x0; x <= x1; ++x) {
    const auto c = static_cast<std::size_t>(x - x0);
    rle.column(x);
    if ((top[c] != 0) != rle.inside()) rle.change(x, y0);
    for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) rle.change(x, change_y[k]);
  }
  return rle.finish();
}
}  // namespace

std::vector<std::uint32_t> coco_rle(const Image<std::uint32_t>& image, std::uint32_t id) {
  return rle_in_box(image.width, image.height, 0, image.width - 1, 0, image.height - 1,
                    [&](int x, int y) { return image.at(x, y) == id; });
}

FrameTruth frame_truth(const Environment& env, const TruthLegend& legend, const Camera& camera,
                       const FaceIdImage& face, const DepthImage& depth,
                       const std::vector<double>& coverage, double min_visible_pixels) {
  FrameTruth out;
  IdRuns& ids = out.ids;
  ids.width = face.width;
  ids.height = face.height;
  ids.line.reserve(static_cast<std::size_t>(face.height) + 1);
  ids.line.push_back(0);
  // The ids' runs and the mask of every object in one pass over runs of one object:
  // bounds, count, nearest range. An Environment object's faces are consecutive, so a
  // face is looked up only when it leaves the last one's object.
  struct Mask {
    int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1,
        y1 = -1;
    std::uint64_t count = 0;
    float nearest = std::numeric_limits<float>::infinity();
  };
  std::vector<Mask> masks(legend.objects.size() + 1);
  unsigned first = 0, count = 0;  // the faces [first, first + count) are of object `part_id`
  std::uint32_t part_id = 0;
  auto id_of = [&](unsigned f) {
    if (f - first < count) return part_id;
    const std::uint32_t part = env.faces[f].object;
    const Object& o = env.objects[part];
    const bool in_range = f >= o.first_face && f - o.first_face < o.face_count;
    first = in_range ? o.first_face : f;
    count = in_range ? o.face_count : 1;
    part_id = legend.id_of_part[part];
    return part_id;
  };
  for (int y = 0; y < face.height; ++y) {
    const unsigned* faces = face.row(y);
    const float* d = depth.row(y);
    for (int x = 0; x < face.width;) {
      const int start = x;
      const unsigned f = faces[x++];
      std::uint32_t id = 0;
      if (f == no_face) {
        x = run_end(faces, x, face.width, no_face, 1);
      } else {
        id = id_of(f);
        // The run goes on over this object's faces, then over those of its other parts.
        for (;;) {
          x = run_end(faces, x, face.width, first, count);
          if (x == face.width || faces[x] == no_face || id_of(faces[x]) != id) break;
        }
      }
      ids.runs.push_back({start, id, id == 0 ? 0u : legend.objects[id - 1].class_id});
      Mask& m = masks[id];
      m.x0 = std::min(m.x0, start);
      m.x1 = std::max(m.x1, x - 1);
      m.y0 = std::min(m.y0, y);
      m.y1 = std::max(m.y1, y);
      m.count += static_cast<std::uint64_t>(x - start);
      // (The nearest range is not listed for the sky and the terrain.)
      if (id != 0 && legend.objects[id - 1].layer != Layer::terrain)
        m.nearest = std::min(m.nearest, least(d + start, x - start));
    }
    ids.line.push_back(ids.runs.size());
  }
  for (const TruthObject& o : legend.objects) {
    if (o.layer == Layer::terrain) continue;
    double visible = 0.0;
    for (std::uint32_t p : o.parts) visible += coverage[p];
    const Mask& m = masks[o.id];
    const bool drawn = visible > 0.0 || m.count > 0;
    // Not drawn, and its bounds beyond one of the view's planes (as Frame 2 culls): its
    // footprint is empty.
    if (!drawn && box_outside(camera, o.bounds_min, o.bounds_max)) continue;
    const Footprint print = footprint(env, o.parts, camera, &legend.convex_part);
    if (!drawn && print.pixels <= 0.0) continue;
    ObjectTruth t;
    t.id = o.id;
    t.visible_pixels = visible;
    t.unoccluded_pixels = print.pixels;
    t.visible_fraction = print.pixels > 0.0 ? std::min(1.0, visible / print.pixels) : 0.0;
    t.truncated = print.truncated;
    t.mask_pixels = m.count;
    t.has_mask = m.count > 0;
    if (t.has_mask) {
      t.bbox[0] = m.x0;
      t.bbox[1] = m.y0;
      t.bbox[2] = m.x1 - m.x0 + 1;
      t.bbox[3] = m.y1 - m.y0 + 1;
      t.nearest_range = static_cast<double>(m.nearest);
      t.rle = rle_of_runs(ids, o.id, m.x0, m.x1, m.y0, m.y1);
    } else {
      t.rle = {static_cast<std::uint32_t>(face.size())};
    }
    const dvec3 d = 0.5 * (o.bounds_min + o.bounds_max) - camera.position;
    const double su = glm::dot(camera.axes[0], d), sv = glm::dot(camera.axes[1], d),
                 sw = glm::dot(camera.axes[2], d);
    t.range = glm::length(d);
    t.azimuth = std::atan2(sv, su) / degrees;
    t.elevation = std::atan2(sw, std::hypot(su, sv)) / degrees;
    t.below_threshold = visible < min_visible_pixels;
    out.objects.push_back(std::move(t));
  }
  return out;
}

namespace {
/// The camera's intrinsics in pixels and the world-from-camera rotation's columns:
/// camera x right (v), y down (−w), z forward (u).
struct CameraFigures {
  double fx, fy, cx, cy;
  dvec3 x, y, z;
};
CameraFigures camera_figures(const Camera& c) {
  return {c.width / (2.0 * c.tan_half_h),
          c.height / (2.0 * c.tan_half_v),
          c.width / 2.0,
          c.height / 2.0,
          c.axes[1],
          -c.axes[2],
          c.axes[0]};
}
}  // namespace

nlohmann::json camera_truth_json(const FrameSpec& spec) {
  const Camera& c = spec.camera;
  const auto [fx, fy, cx, cy, x, y, z] = camera_figures(c);
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) m.push_back({x[r], y[r], z[r], c.position[r]});
  m.push_back({0.0, 0.0, 0.0, 1.0});
  return {{"width", c.width},
          {"height", c.height},
          {"fx", fx},
          {"fy", fy},
          {"cx", cx},
          {"cy", cy},
          {"K", {{fx, 0.0, cx}, {0.0, fy, cy}, {0.0, 0.0, 1.0}}},
          {"world_from_camera", m},
          {"near", c.near},
          {"fov_horizontal", 2.0 * std::atan(c.tan_half_h) / degrees},
          {"fov_vertical", 2.0 * std::atan(c.tan_half_v) / degrees},
          {"lat", spec.geodetic.lat},
          {"lon", spec.geodetic.lon},
          {"height_ellipsoidal", spec.geodetic.height},
          {"heading", spec.attitude.heading},
          {"pitch", spec.attitude.pitch},
          {"roll", spec.attitude.roll}};
}

std::vector<std::string> segmentation_texts(const FrameTruth& truth) {
  std::vector<std::string> texts(truth.objects.size());
  for (std::size_t k = 0; k < texts.size(); ++k) {
    JsonText j(texts[k]);
    const std::vector<std::uint32_t>& rle = truth.objects[k].rle;
    j.raw("{")
        .key("counts")
        .raw("[")
        .integers(rle)
        .raw("],")
        .key("size")
        .raw("[")
        .integer(truth.ids.height)
        .raw(",");
    j.integer(truth.ids.width).raw("]}");
  }
  return texts;
}

std::string frame_truth_text(const FrameSpec& spec, const TruthLegend& legend,
                             const FrameTruth& truth, const std::string& image_file,
                             const std::string& display_file,
                             const std::vector<std::string>& segmentations) {
  std::string out;
  out.reserve(4096);
  JsonText j(out);
  const Camera& c = spec.camera;
  const auto [fx, fy, cx, cy, x, y, z] = camera_figures(c);
  j.raw("{").key("camera").raw("{").key("K").raw("[[").number(fx).raw(",").number(0.0).raw(",");
  j.number(cx).raw("],[").number(0.0).raw(",").number(fy).raw(",").number(cy).raw("],[");
  j.number(0.0).raw(",").number(0.0).raw(",").number(1.0).raw("]],");
  j.key("cx").number(cx).raw(",").key("cy").number(cy).raw(",");
  j.key("fov_horizontal").number(2.0 * std::atan(c.tan_half_h) / degrees).raw(",");
  j.key("fov_vertical").number(2.0 * std::atan(c.tan_half_v) / degrees).raw(",");
  j.key("fx").number(fx).raw(",").key("fy").number(fy).raw(",");
  j.key("heading").number(spec.attitude.heading).raw(",").key("height").integer(c.height);
  j.raw(",").key("height_ellipsoidal").number(spec.geodetic.height).raw(",");
  j.key("lat").number(spec.geodetic.lat).raw(",").key("lon").number(spec.geodetic.lon);
  j.raw(",").key("near").number(c.near).raw(",").key("pitch").number(spec.attitude.pitch);
  j.raw(",").key("roll").number(spec.attitude.roll).raw(",").key("width").integer(c.width);
  j.raw(",").key("world_from_camera").raw("[");
  for (int r = 0; r < 3; ++r) {
    j.raw("[").number(x[r]).raw(",").number(y[r]).raw(",").number(z[r]).raw(",");
    j.number(c.position[r]).raw("],");
  }
  j.raw("[").number(0.0).raw(",").number(0.0).raw(",").number(0.0).raw(",").number(1.0);
  j.raw("]]},").key("file").string(display_file).raw(",").key("frame").integer(spec.frame);
  j.raw(",").key("objects").raw("[");
  for (std::size_t k = 0; k < truth.objects.size(); ++k) {
    const ObjectTruth& t = truth.objects[k];
    const TruthObject& o = legend.objects[t.id - 1];
    j.raw(k ? ",{" : "{");
    j.key("azimuth").number(t.azimuth).raw(",").key("bbox");
    if (t.has_mask) {
      j.raw("[").integer(t.bbox[0]).raw(",").integer(t.bbox[1]).raw(",").integer(t.bbox[2]);
      j.raw(",").integer(t.bbox[3]).raw("]");
    } else {
      j.raw("null");
    }
    j.raw(",").key("below_threshold").boolean(t.below_threshold).raw(",").key("class");
    j.string(o.category).raw(",").key("class_id").integer(o.class_id).raw(",");
    j.key("elevation").number(t.elevation).raw(",").key("id").integer(t.id).raw(",");
    j.key("mask_pixels").integer(static_cast<std::int64_t>(t.mask_pixels)).raw(",");
    j.key("name").string(o.name).raw(",").key("nearest_range");
    if (t.has_mask)
      j.number(t.nearest_range);
    else
      j.raw("null");
    j.raw(",").key("range").number(t.range).raw(",").key("segmentation").raw(segmentations[k]);
    j.raw(",").key("truncated").boolean(t.truncated).raw(",");
    j.key("unoccluded_pixels").number(t.unoccluded_pixels).raw(",");
    j.key("visible_fraction").number(t.visible_fraction).raw(",");
    j.key("visible_pixels").number(t.visible_pixels).raw("}");
  }
  j.raw("],").key("time").number(spec.time).raw(",").key("truth_image").string(image_file);
  j.raw("}");
  return out;
}

nlohmann::json frame_truth_json(const FrameSpec& spec, const TruthLegend& legend,
                                const FrameTruth& truth, const std::string& image_file) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectTruth& t : truth.objects) {
    const TruthObject& o = legend.objects[t.id - 1];
    nlohmann::json j = {{"id", t.id},
                        {"name", o.name},
                        {"class", o.category},
                        {"class_id", o.class_id},
                        {"visible_pixels", t.visible_pixels},
                        {"mask_pixels", t.mask_pixels},
                        {"unoccluded_pixels", t.unoccluded_pixels},
                        {"visible_fraction", t.visible_fraction},
                        {"truncated", t.truncated},
                        {"range", t.range},
                        {"azimuth", t.azimuth},
                        {"elevation", t.elevation},
                        {"below_threshold", t.below_threshold}};
    j["bbox"] = t.has_mask ? nlohmann::json{t.bbox[0], t.bbox[1], t.bbox[2], t.bbox[3]}
                           : nlohmann::json(nullptr);
    j["nearest_range"] = t.has_mask ? nlohmann::json(t.nearest_range) : nlohmann::json(nullptr);
    j["segmentation"] = {{"counts", t.rle}, {"size", {truth.ids.height, truth.ids.width}}};
    objects.push_back(std::move(j));
  }
  return {{"frame", spec.frame},
          {"time", spec.time},
          {"truth_image", image_file},
          {"camera", camera_truth_json(spec)},
          {"objects", objects}};
}

}  // namespace aeoss
