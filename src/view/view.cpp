#include "view/view.hpp"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace aeoss {

dvec3 to_station(const Camera& camera, const dvec3& enu) {
  const dvec3 d = enu - camera.position;
  return {glm::dot(d, camera.axes[0]), glm::dot(d, camera.axes[1]), glm::dot(d, camera.axes[2])};
}

ScreenVertex project(const Camera& c, const dvec3& p) {
  return {(p.y / p.x / c.tan_half_h + 1.0) * c.width / 2.0,
          (1.0 - p.z / p.x / c.tan_half_v) * c.height / 2.0};
}

namespace {

/// Signed distance of p inside a clip plane (>= 0 is kept).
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
dvec3 cut(const dvec3& a, double da, const dvec3& b, double db) {
  const bool swap = std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z);
  const dvec3& p = swap ? b : a;
  const dvec3& q = swap ? a : b;
  const double dp = swap ? db : da, dq = swap ? da : db;
  return p + (q - p) * (dp / (dp - dq));
}

/// Sutherland–Hodgman against one plane; `out` receives the kept polygon.
void clip(const std::vector<dvec3>& in, ClipPlane plane, const Camera& c, std::vector<dvec3>& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const dvec3& a = in[i];
    const dvec3& b = in[(i + 1) % n];
    const double da = plane(a, c), db = plane(b, c);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(cut(a, da, b, db));
  }
}

}  // namespace

View build_view(const Environment& env, const std::vector<float>& tones, const Camera& camera) {
  View view;
  view.stats.faces = static_cast<int>(env.faces.size());

  std::vector<std::uint32_t> order(env.objects.size());
  std::iota(order.begin(), order.end(), 0u);
  std::vector<double> distance(env.objects.size());
  for (std::size_t i = 0; i < env.objects.size(); ++i)
    distance[i] = glm::length(env.objects[i].centroid - camera.position);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Layer la = env.objects[a].layer, lb = env.objects[b].layer;
    if (la != lb) return la < lb;
    return distance[a] < distance[b];
  });

  std::vector<dvec3> poly, scratch;
  for (std::uint32_t o : order) {
    const Object& object = env.objects[o];
    for (std::uint32_t f = object.first_face; f < object.first_face + object.face_count; ++f) {
      const Face& face = env.faces[f];
      if (glm::dot(face.normal, camera.position) - face.offset <= 0.0) {
        ++view.stats.culled_back;
        continue;
      }
      poly.clear();
      for (std::uint32_t v : face.vertices) poly.push_back(to_station(camera, env.vertices[v]));
      for (ClipPlane plane : clip_planes) {
        clip(poly, plane, camera, scratch);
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
      out.tone = tones[f];
      for (const dvec3& p : poly) out.corners.push_back(project(camera, p));
      out.normal = {glm::dot(face.normal, camera.axes[0]), glm::dot(face.normal, camera.axes[1]),
                    glm::dot(face.normal, camera.axes[2])};
      out.offset = face.offset - glm::dot(face.normal, camera.position);
      view.polygons.push_back(std::move(out));
      ++view.stats.kept;
    }
  }
  return view;
}

}  // namespace aeoss
