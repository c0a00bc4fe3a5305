#include "scene/priority.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace aeoss {

namespace {

constexpr double eps = 1e-6;  // metres: a cluster may touch a plane from either side

struct Side {
  bool front = false;  ///< every vertex at or in front of the plane
  bool back = false;   ///< every vertex at or behind the plane
};

struct Builder {
  const Environment& env;
  std::vector<std::vector<std::uint32_t>> vertices;  ///< per cluster, distinct
  std::vector<PriorityNode> nodes;
  std::vector<UnseparatedPair> unseparated;

  explicit Builder(const Environment& e) : env(e), vertices(e.clusters.size()) {
    for (std::size_t c = 0; c < env.clusters.size(); ++c) {
      auto& v = vertices[c];
      for (std::uint32_t o : env.clusters[c].objects) {
        const Object& obj = env.objects[o];
        for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
          v.insert(v.end(), env.faces[f].vertices.begin(), env.faces[f].vertices.end());
      }
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
  }

  [[nodiscard]] Side classify(std::uint32_t c, const dvec3& n, double d) const {
    const Cluster& k = env.clusters[c];
    const dvec3 centre = (k.bounds_min + k.bounds_max) * 0.5,
                half = (k.bounds_max - k.bounds_min) * 0.5;
    const double s = glm::dot(n, centre) - d;
    const double r = std::abs(n.x) * half.x + std::abs(n.y) * half.y + std::abs(n.z) * half.z;
    if (s - r >= -eps && s + r <= eps) return {true, true};
    if (s - r >= -eps) return {true, false};
    if (s + r <= eps) return {false, true};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::uint32_t v : vertices[c]) {
      const double x = glm::dot(n, env.vertices[v]) - d;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    return {lo >= -eps, hi <= eps};
  }

  /// Splits `set` by (n, d) if every cluster lies on one side; returns min(front, back) or -1.
  int score(const std::vector<std::uint32_t>& set, const dvec3& n, double d) const {
    int front = 0, back = 0;
    for (std::uint32_t c : set) {
      const Side s = classify(c, n, d);
      if (s.front)
        ++front;
      else if (s.back)
        ++back;
      else
        return -1;
    }
    return std::min(front, back) > 0 ? std::min(front, back) : -1;
  }

  /// The most balanced axis-aligned gap between the clusters' bounds.
  bool axis_gap(const std::vector<std::uint32_t>& set, dvec3& normal, double& offset,
                int& best) const {
    std::vector<std::uint32_t> sorted = set;
    bool found = false;
    for (int axis = 0; axis < 3; ++axis) {
      std::sort(sorted.begin(), sorted.end(), [&](std::uint32_t a, std::uint32_t b) {
        return env.clusters[a].bounds_min[axis] < env.clusters[b].bounds_min[axis];
      });
      double reach = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 1; k < sorted.size(); ++k) {
        reach = std::max(reach, env.clusters[sorted[k - 1]].bounds_max[axis]);
        const double next = env.clusters[sorted[k]].bounds_min[axis];
        if (reach > next + eps) continue;
        const int s = static_cast<int>(std::min(k, sorted.size() - k));
        if (s > best) {
          best = s;
          normal = dvec3(0.0);
          normal[axis] = 1.0;
          offset = std::min(reach, next) + std::abs(next - reach) / 2;
          found = true;
        }
      }
    }
    return found;
  }

  bool face_plane(const std::vector<std::uint32_t>& set, dvec3& normal, double& offset,
                  int& best) const {
    // At most about 512 candidate planes, drawn evenly from the clusters' faces.
    std::size_t total = 0;
    for (std::uint32_t c : set)
      for (std::uint32_t o : env.clusters[c].objects) total += env.objects[o].face_count;
    const std::size_t stride = std::max<std::size_t>(1, total / 512);
    std::size_t k = 0;
    bool found = false;
    const int perfect = static_cast<int>(set.size() / 2);
    for (std::uint32_t c : set)
      for (std::uint32_t o : env.clusters[c].objects) {
        const Object& obj = env.objects[o];
        for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f, ++k) {
          if (k % stride) continue;
          const Face& face = env.faces[f];
          const int s = score(set, face.normal, face.offset);
          if (s > best) {
            best = s;
            normal = face.normal;
            offset = face.offset;
            found = true;
            if (s == perfect) return true;
          }
        }
      }
    return found;
  }

  /// One child of a node still to be built: the clusters on its side of the node's plane.
  struct Pending {
    std::vector<std::uint32_t> set;
    int parent = -1;
    bool front = false;
  };

  /// The tree over `root`, built depth first with a stack of its own rather than by
  /// recursion, so that a deep tree (a split can take one cluster off at a time) never
  /// depends on the thread's stack. Nodes are numbered as the recursion numbered them
  /// (a node, its front subtree, then its back subtree). Returns the root's index.
  int build(std::vector<std::uint32_t> root) {
    const int first = static_cast<int>(nodes.size());
    std::vector<Pending> stack;
    stack.push_back({std::move(root), -1, false});
    while (!stack.empty()) {
      Pending p = std::move(stack.back());
      stack.pop_back();
      const int id = build_node(std::move(p.set), stack);
      if (p.parent >= 0) {
        PriorityNode& parent = nodes[static_cast<std::size_t>(p.parent)];
        (p.front ? parent.front : parent.back) = id;
      }
    }
    return first;
  }

  /// One node over `set`; when a plane splits it, its two sides go onto `stack` (front
  /// on top, so it is built first).
  int build_node(std::vector<std::uint32_t> set, std::vector<Pending>& stack) {
    const int id = static_cast<int>(nodes.size());
    nodes.emplace_back();
    {
      PriorityNode& node = nodes.back();
      node.bounds_min = dvec3(std::numeric_limits<double>::infinity());
      node.bounds_max = -node.bounds_min;
      node.units = static_cast<int>(set.size());
      for (std::uint32_t c : set) {
        for (std::uint32_t o : env.clusters[c].objects)
          node.faces += static_cast<int>(env.objects[o].face_count);
        node.bounds_min = glm::min(node.bounds_min, env.clusters[c].bounds_min);
        node.bounds_max = glm::max(node.bounds_max, env.clusters[c].bounds_max);
      }
    }
    if (set.size() > 1) {
      dvec3 n(0.0);
      double d = 0.0;
      int best = 0;
      const bool split = axis_gap(set, n, d, best) || face_plane(set, n, d, best);
      if (split) {
        std::vector<std::uint32_t> front, back;
        for (std::uint32_t c : set) (classify(c, n, d).front ? front : back).push_back(c);
        // A plane that leaves every cluster on one side splits nothing: building that side
        // again would never end (seen with clang's build of a fuzzed mesh). A leaf then.
        if (!front.empty() && !back.empty()) {
          nodes[static_cast<std::size_t>(id)].normal = n;
          nodes[static_cast<std::size_t>(id)].offset = d;
          stack.push_back({std::move(back), id, false});
          stack.push_back({std::move(front), id, true});
          return id;
        }
      }
      for (std::size_t i = 0; i < set.size(); ++i)
        for (std::size_t j = i + 1; j < set.size(); ++j) {
          const Cluster &a = env.clusters[set[i]], &b = env.clusters[set[j]];
          const bool overlap = glm::all(glm::lessThanEqual(a.bounds_min, b.bounds_max + eps)) &&
                               glm::all(glm::lessThanEqual(b.bounds_min, a.bounds_max + eps));
          if (overlap && !separable(env, set[i], set[j]))
            unseparated.push_back({std::min(set[i], set[j]), std::max(set[i], set[j])});
        }
    }
    nodes[static_cast<std::size_t>(id)].clusters = std::move(set);
    return id;
  }
};

/// Vertices of one cluster, distinct.
std::vector<dvec3> points_of(const Environment& env, std::uint32_t c) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t o : env.clusters[c].objects) {
    const Object& obj = env.objects[o];
    for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
      ids.insert(ids.end(), env.faces[f].vertices.begin(), env.faces[f].vertices.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<dvec3> out;
  for (std::uint32_t v : ids) out.push_back(env.vertices[v]);
  return out;
}

}  // namespace

bool separable(const Environment& env, std::uint32_t a, std::uint32_t b) {
  const std::vector<dvec3> pa = points_of(env, a), pb = points_of(env, b);
  auto apart = [&](const dvec3& n) {
    if (!(glm::length(n) > 1e-12)) return false;
    const dvec3 u = glm::normalize(n);
    double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
    for (const dvec3& p : pa)
      amin = std::min(amin, glm::dot(u, p)), amax = std::max(amax, glm::dot(u, p));
    for (const dvec3& p : pb)
      bmin = std::min(bmin, glm::dot(u, p)), bmax = std::max(bmax, glm::dot(u, p));
    return amax <= bmin + eps || bmax <= amin + eps;
  };
  std::vector<dvec3> normals{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<dvec3> edges_a, edges_b;
  for (std::uint32_t c : {a, b})
    for (std::uint32_t o : env.clusters[c].objects) {
      const Object& obj = env.objects[o];
      for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f) {
        const Face& face = env.faces[f];
        normals.push_back(face.normal);
        auto& edges = c == a ? edges_a : edges_b;
        for (std::size_t i = 0; i < face.vertices.size(); ++i)
          edges.push_back(env.vertices[face.vertices[(i + 1) % face.vertices.size()]] -
                          env.vertices[face.vertices[i]]);
      }
    }
  for (const dvec3& n : normals)
    if (apart(n)) return true;
  // Edge-edge axes complete the separating-axis test for convex solids; skipped for
  // very detailed pairs, where the face planes already decide in practice.
  if (edges_a.size() * edges_b.size() <= 40000)
    for (const dvec3& ea : edges_a)
      for (const dvec3& eb : edges_b)
        if (apart(glm::cross(ea, eb))) return true;
  return false;
}

Cluster object_cluster(const Environment& env, std::uint32_t object) {
  const Object& obj = env.objects[object];
  Cluster c;
  c.name = obj.name;
  c.objects = {object};
  c.layer = obj.layer;
  c.centroid = obj.centroid;
  c.bounds_min = obj.bounds_min;
  c.bounds_max = obj.bounds_max;
  for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f)
    c.corners.insert(c.corners.end(), env.faces[f].vertices.begin(), env.faces[f].vertices.end());
  std::sort(c.corners.begin(), c.corners.end());
  c.corners.erase(std::unique(c.corners.begin(), c.corners.end()), c.corners.end());
  lowest_first(env, c.corners);
  c.corners.shrink_to_fit();
  return c;
}

void lowest_first(const Environment& env, std::vector<std::uint32_t>& corners) {
  std::stable_sort(corners.begin(), corners.end(), [&](std::uint32_t a, std::uint32_t b) {
    return env.vertices[a].z < env.vertices[b].z;
  });
}

void build_priority(Environment& env) {
  env.clusters.clear();
  env.priority.clear();
  env.unseparated.clear();
  std::vector<std::uint32_t> all;
  for (std::uint32_t o = 0; o < env.objects.size(); ++o) {
    Object& obj = env.objects[o];
    obj.cluster = static_cast<std::uint32_t>(env.clusters.size());
    if (obj.layer == Layer::solid) all.push_back(obj.cluster);
    env.clusters.push_back(object_cluster(env, o));
  }
  if (all.empty()) return;
  Builder b(env);
  b.build(std::move(all));
  env.priority = std::move(b.nodes);
  env.unseparated = std::move(b.unseparated);
}

namespace {

/// Whether two convex polygons in plan (x, y) overlap by more than `margin` metres along
/// every separating direction (2D separating-axis test over both polygons' edges).
bool plan_overlap(const std::vector<dvec2>& a, const std::vector<dvec2>& b, double margin) {
  for (const auto* poly : {&a, &b})
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const dvec2 e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const dvec2 n = glm::normalize(dvec2(-e.y, e.x));
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const dvec2& p : a)
        amin = std::min(amin, glm::dot(n, p)), amax = std::max(amax, glm::dot(n, p));
      for (const dvec2& p : b)
        bmin = std::min(bmin, glm::dot(n, p)), bmax = std::max(bmax, glm::dot(n, p));
      if (amax <= bmin + margin || bmax <= amin + margin) return false;
    }
  return true;
}

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_decals(const Environment& env) {
  constexpr double margin = 0.05;
  std::vector<std::uint32_t> decals;
  for (std::uint32_t o = 0; o < env.objects.size(); ++o)
    if (env.objects[o].layer == Layer::decal) decals.push_back(o);
  auto tops = [&](std::uint32_t o) {
    std::vector<std::vector<dvec2>> out;
    const Object& obj = env.objects[o];
    for (std::uint32_t f = obj.first_face; f < obj.first_face + obj.face_count; ++f) {
      if (env.faces[f].normal.z < 0.5) continue;
      std::vector<dvec2> p;
      for (std::uint32_t v : env.faces[f].vertices)
        p.emplace_back(env.vertices[v].x, env.vertices[v].y);
      out.push_back(std::move(p));
    }
    return out;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < decals.size(); ++i)
    for (std::size_t j = i + 1; j < decals.size(); ++j) {
      const Object &a = env.objects[decals[i]], &b = env.objects[decals[j]];
      if (a.where.line == b.where.line && a.where.file == b.where.file)
        continue;  // parts of one object
      if (a.bounds_max.x <= b.bounds_min.x + margin || b.bounds_max.x <= a.bounds_min.x + margin ||
          a.bounds_max.y <= b.bounds_min.y + margin || b.bounds_max.y <= a.bounds_min.y + margin)
        continue;
      bool overlap = false;
      for (const auto& pa : tops(decals[i]))
        for (const auto& pb : tops(decals[j])) overlap = overlap || plan_overlap(pa, pb, margin);
      if (overlap) out.emplace_back(decals[i], decals[j]);
    }
  return out;
}

std::vector<std::uint32_t> priority_order(const Environment& env, const dvec3& eye) {
  std::vector<std::uint32_t> order;
  if (env.priority.empty()) return order;
  std::function<void(int)> visit = [&](int id) {
    const PriorityNode& node = env.priority[static_cast<std::size_t>(id)];
    if (node.is_leaf()) {
      std::vector<std::uint32_t> leaf = node.clusters;
      std::stable_sort(leaf.begin(), leaf.end(), [&](std::uint32_t a, std::uint32_t b) {
        return glm::length(env.clusters[a].centroid - eye) <
               glm::length(env.clusters[b].centroid - eye);
      });
      order.insert(order.end(), leaf.begin(), leaf.end());
      return;
    }
    const bool in_front = glm::dot(node.normal, eye) - node.offset > 0.0;
    visit(in_front ? node.front : node.back);
    visit(in_front ? node.back : node.front);
  };
  visit(0);
  return order;
}

}  // namespace aeoss
