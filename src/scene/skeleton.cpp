#include "scene/skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/shapes.hpp"

namespace aeoss {

namespace {

double cross(const dvec2& a, const dvec2& b) { return a.x * b.y - a.y * b.x; }

/// A corner of the moving wavefront: where side `left` (which ends here) and side
/// `right` (which starts here) meet, at `pos` at the simulation's current time.
struct Corner {
  dvec2 pos;
  dvec2 vel;
  std::size_t left = 0, right = 0;
  std::size_t node = 0;  ///< the skeleton node it set out from
  std::size_t prev = 0, next = 0;
  bool active = true;
};

/// A piece of the skeleton, from node `a` to node `b`, between two sides' faces.
struct Arc {
  std::size_t a, b, face1, face2;
};

class Wavefront {
 public:
  /// The rings: the outline counter-clockwise, then its holes clockwise.
  explicit Wavefront(const std::vector<std::vector<dvec2>>& rings) {
    for (const std::vector<dvec2>& ring : rings) {
      const std::size_t first = points_.size(), n = ring.size();
      for (std::size_t i = 0; i < n; ++i) {
        points_.push_back(ring[i]);
        ring_next_.push_back(first + (i + 1) % n);
        ring_prev_.push_back(first + (i + n - 1) % n);
      }
      whole_ += twice_signed_area(ring);
    }
    n_ = points_.size();
    size_ = diagonal(rings.front());  // the holes lie inside
    eps_ = 1e-9 * std::max(1.0, size_);
    for (std::size_t i = 0; i < n_; ++i) {
      const dvec2 d = glm::normalize(points_[ring_next_[i]] - points_[i]);
      dir_.push_back(d);
      normal_.emplace_back(-d.y, d.x);
    }
    for (std::size_t i = 0; i < n_; ++i) {
      Corner c;
      c.pos = points_[i];
      c.left = ring_prev_[i];
      c.right = i;
      c.vel = velocity(c.left, c.right);
      c.node = add_node(points_[i]);
      c.prev = ring_prev_[i];
      c.next = ring_next_[i];
      corners_.push_back(c);
    }
  }

  /// Runs every event; false when the wavefront does not collapse consistently.
  bool run() {
    // In general position a skeleton of n sides has fewer than 2n events (edge events,
    // and one split per reflex corner); twice that and more, and they do not converge.
    const std::size_t limit = 4 * n_ + 16;
    for (std::size_t step = 0; step < limit; ++step) {
      if (!std::any_of(corners_.begin(), corners_.end(), [](const Corner& c) { return c.active; }))
        return true;
      Event e = earliest();
      if (!e.found) return false;
      advance(e.time);
      if (e.split)
        split(e.corner, e.edge_start);
      else
        collapse_edge(e.corner);
    }
    return false;
  }

  std::optional<StraightSkeleton> faces() const {
    StraightSkeleton out;
    out.reach = time_;
    out.size = size_;
    // Nodes closer than 1e-6 of the outline's size are one: events that would coincide
    // on an exact outline come apart by rounding. Each node is replaced by the first
    // close to it. (Those a footprint stored in degrees puts micrometres apart stay
    // apart: merged, their faces' planes would no longer meet there.)
    const double merge = 1e3 * eps_;
    std::vector<std::size_t> same(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      same[i] = i;
      for (std::size_t j = 0; j < i; ++j)
        if (same[j] == j && glm::length(nodes_[i] - nodes_[j]) <= merge) {
          same[i] = j;
          break;
        }
    }
    double total = 0.0;
    for (std::size_t k = 0; k < n_; ++k) {
      // The face's boundary: its side, then the skeleton from the side's end back to its
      // start, through the arcs that border it.
      std::vector<std::size_t> arcs;
      for (std::size_t i = 0; i < arcs_.size(); ++i)
        if (arcs_[i].face1 == k || arcs_[i].face2 == k) arcs.push_back(i);
      std::vector<char> used(arcs.size(), 0);
      std::vector<dvec2> points{points_[k], points_[ring_next_[k]]};
      std::size_t at = ring_next_[k];
      for (std::size_t guard = 0; at != k; ++guard) {
        if (guard > arcs.size()) return std::nullopt;
        bool moved = false;
        for (std::size_t j = 0; j < arcs.size() && !moved; ++j) {
          const Arc& arc = arcs_[arcs[j]];
          if (used[j] || (arc.a != at && arc.b != at)) continue;
          used[j] = 1;
          at = arc.a == at ? arc.b : arc.a;
          moved = true;
          if (at != k) points.push_back(nodes_[same[at]]);
        }
        if (!moved) return std::nullopt;
      }
      // Nodes met by several events at one point are one corner of the face.
      std::vector<dvec2> face;
      for (const dvec2& p : points)
        if (face.empty() || glm::length(p - face.back()) > merge) face.push_back(p);
      while (face.size() > 1 && glm::length(face.front() - face.back()) <= merge) face.pop_back();
      const double area = twice_signed_area(face);
      if (area < -eps_ * eps_) return std::nullopt;
      total += area;
      out.faces.push_back(
          {k, ring_prev_[k], ring_next_[k], points_[k], points_[ring_next_[k]], std::move(face)});
      out.sides.emplace_back(points_[k], points_[ring_next_[k]]);
    }
    if (std::abs(total - whole_) > 1e-6 * whole_) return std::nullopt;
    return out;
  }

 private:
  struct Event {
    bool found = false;
    bool split = false;
    double time = std::numeric_limits<double>::infinity();
    std::size_t corner = 0;      ///< edge event: the edge's first corner; split: the reflex one
    std::size_t edge_start = 0;  ///< split: the first corner of the side it runs into
  };

  /// The corner's velocity: it stays on both sides' lines, each moving inward at unit
  /// speed. Parallel lines: along their normal; opposite ones: still (they have met).
  dvec2 velocity(std::size_t left, std::size_t right) const {
    const dvec2 a = normal_[left], b = normal_[right];
    const double det = cross(a, b);
    if (std::abs(det) < 1e-12) return glm::dot(a, b) > 0 ? a : dvec2(0.0);
    return {(b.y - a.y) / det, (a.x - b.x) / det};
  }

  std::size_t add_node(const dvec2& p) {
    nodes_.push_back(p);
    return nodes_.size() - 1;
  }

  Event earliest() const {
    Event best;
    auto offer = [&](double t, bool split, std::size_t corner, std::size_t edge_start) {
      // Simultaneous events: edge events first.
      if (t < best.time - eps_ || (!split && best.split && t <= best.time + eps_)) {
        best = {true, split, std::max(t, time_), corner, edge_start};
      }
    };
    for (std::size_t i = 0; i < corners_.size(); ++i) {
      const Corner& v = corners_[i];
      if (!v.active) continue;
      // Edge event: v and its successor meet, their side gone.
      const Corner& w = corners_[v.next];
      const dvec2 d = dir_[v.right];
      const double s = glm::dot(d, w.pos - v.pos);
      const double rate = glm::dot(d, w.vel - v.vel);
      if (s <= eps_)
        offer(time_, false, i, 0);
      else if (rate < -1e-12)
        offer(time_ + s / -rate, false, i, 0);
      // Split event: a reflex corner runs into a side of its own wavefront; so may a
      // corner between two sides on one line (where a split or a collapse joined them).
      const double turn = cross(dir_[v.left], dir_[v.right]);
      if (turn > 1e-12 || (turn >= -1e-12 && glm::dot(dir_[v.left], dir_[v.right]) < 0)) continue;
      for (std::size_t j = 0; j < corners_.size(); ++j) {
        const Corner& a = corners_[j];
        // Not its own sides. Any other side may be met, of its own wavefront or of
        // another (a hole's, or the outline's): the earliest event of all is always one
        // inside a single part of the shrinking polygon.
        if (!a.active || j == i || a.next == i) continue;
        const Corner& b = corners_[a.next];
        const std::size_t e = a.right;
        const double gap = glm::dot(normal_[e], v.pos - points_[e]) - time_;
        const double closing = 1.0 - glm::dot(normal_[e], v.vel);
        if (gap < -eps_ || closing <= 1e-12) continue;
        const double tau = std::max(0.0, gap) / closing;
        const dvec2 x = v.pos + tau * v.vel;
        const dvec2 pa = a.pos + tau * a.vel, pb = b.pos + tau * b.vel;
        const double along = glm::dot(dir_[e], x - pa), length = glm::dot(dir_[e], pb - pa);
        if (along < -eps_ || along > length + eps_) continue;
        offer(time_ + tau, true, i, j);
      }
    }
    return best;
  }

  void advance(double t) {
    const double dt = t - time_;
    for (Corner& c : corners_)
      if (c.active) c.pos += dt * c.vel;
    time_ = t;
  }

  /// A corner at `pos` between sides `left` and `right`, linked between prev and next.
  std::size_t add_corner(const dvec2& pos, std::size_t node, std::size_t left, std::size_t right,
                         std::size_t prev, std::size_t next) {
    Corner c;
    c.pos = pos;
    c.left = left;
    c.right = right;
    c.vel = velocity(left, right);
    c.node = node;
    c.prev = prev;
    c.next = next;
    corners_.push_back(c);
    const std::size_t id = corners_.size() - 1;
    corners_[prev].next = id;
    corners_[next].prev = id;
    return id;
  }

  void retire(std::size_t i, std::size_t to) {
    Corner& c = corners_[i];
    arcs_.push_back({c.node, to, c.left, c.right});
    c.active = false;
  }

  /// A wavefront down to two corners has no area: they are joined by a ridge.
  void close_if_flat(std::size_t i) {
    if (!corners_[i].active) return;
    const std::size_t j = corners_[i].next;
    if (j == i) {
      corners_[i].active = false;
      return;
    }
    if (corners_[j].next != i) return;
    arcs_.push_back({corners_[i].node, corners_[j].node, corners_[i].left, corners_[i].right});
    corners_[i].active = corners_[j].active = false;
  }

  void collapse_edge(std::size_t i) {
    const std::size_t j = corners_[i].next;
    const dvec2 x = 0.5 * (corners_[i].pos + corners_[j].pos);
    const std::size_t node = add_node(x);
    const std::size_t prev = corners_[i].prev, next = corners_[j].next;
    const std::size_t left = corners_[i].left, right = corners_[j].right;
    retire(i, node);
    retire(j, node);
    if (prev == j) return;  // the wavefront was these two corners alone
    const std::size_t u = add_corner(x, node, left, right, prev, next);
    close_if_flat(u);
  }

  void split(std::size_t v, std::size_t a) {
    const dvec2 x = corners_[v].pos;
    const std::size_t node = add_node(x);
    const std::size_t b = corners_[a].next, e = corners_[a].right;
    const std::size_t prev = corners_[v].prev, next = corners_[v].next;
    const std::size_t left = corners_[v].left, right = corners_[v].right;
    // Into a side of its own wavefront, the corner splits it in two; into a side of
    // another (a hole's, or the outline's), it joins the two into one. The links are
    // the same either way.
    retire(v, node);
    const std::size_t u1 = add_corner(x, node, left, e, prev, b);
    const std::size_t u2 = add_corner(x, node, e, right, a, next);
    close_if_flat(u1);
    close_if_flat(u2);
  }

  std::vector<dvec2> points_;  ///< every ring's corners, one after the other
  std::vector<std::size_t> ring_next_, ring_prev_;
  double whole_ = 0.0;  ///< twice the polygon's area, its holes taken out
  double size_ = 0.0;   ///< the outline's diagonal
  std::size_t n_ = 0;
  double eps_ = 1e-9;
  double time_ = 0.0;
  std::vector<dvec2> dir_, normal_;
  std::vector<Corner> corners_;
  std::vector<dvec2> nodes_;
  std::vector<Arc> arcs_;
};

}  // namespace

std::optional<StraightSkeleton> straight_skeleton(const std::vector<dvec2>& polygon,
                                                  const std::vector<std::vector<dvec2>>& holes) {
  if (polygon.size() < 3 || twice_signed_area(polygon) <= 0.0) return std::nullopt;
  std::vector<std::vector<dvec2>> rings{polygon};
  for (const std::vector<dvec2>& hole : holes) {
    if (hole.size() < 3 || twice_signed_area(hole) >= 0.0) return std::nullopt;
    rings.push_back(hole);
  }
  Wavefront w(rings);
  if (!w.run()) return std::nullopt;
  return w.faces();
}

int make_gables(StraightSkeleton& skeleton) {
  std::vector<SkeletonFace>& faces = skeleton.faces;
  const double tolerance = 1e-9 * std::max(1.0, skeleton.size);
  auto face_of = [&](std::size_t side) -> SkeletonFace* {
    for (SkeletonFace& f : faces)
      if (f.side == side) return &f;
    return nullptr;
  };
  struct Gable {
    std::size_t side;
    dvec2 apex, end;  ///< the ridge's end, and where it moves to on the side
  };
  std::vector<Gable> gables;
  for (const SkeletonFace& end : faces) {
    if (end.points.size() != 3) continue;
    const SkeletonFace* before = face_of(end.before);
    const SkeletonFace* after = face_of(end.after);
    if (before == nullptr || after == nullptr || before == &end || after == &end) continue;
    const dvec2 d_before = glm::normalize(before->b - before->a);
    const dvec2 d_after = glm::normalize(after->b - after->a);
    if (glm::dot(d_before, d_after) > -1.0 + 1e-9) continue;  // not a wing's two sides
    // The apex is the ridge's end only if just the two faces beside it share it.
    const dvec2 apex = end.points[2];
    int sharing = 0;
    for (const SkeletonFace& f : faces)
      for (const dvec2& q : f.points) sharing += glm::length(q - apex) <= tolerance;
    if (sharing != 3) continue;
    // Along the ridge (parallel to the wing's sides) out to the side's line: between the
    // side's corners, or no gable.
    const dvec2 d = glm::normalize(end.b - end.a), n(-d.y, d.x);
    const dvec2 x = apex - glm::dot(n, apex - end.a) / glm::dot(n, d_before) * d_before;
    const double t = glm::dot(d, x - end.a);
    if (t <= tolerance || t >= glm::length(end.b - end.a) - tolerance) continue;
    gables.push_back({end.side, apex, x});
  }
  for (const Gable& g : gables) {
    SkeletonFace& end = *face_of(g.side);
    for (std::size_t beside : {end.before, end.after})
      for (dvec2& q : face_of(beside)->points)
        if (glm::length(q - g.apex) <= tolerance) q = g.end;
    end.points.clear();
  }
  faces.erase(std::remove_if(faces.begin(), faces.end(),
                             [](const SkeletonFace& f) { return f.points.empty(); }),
              faces.end());
  return static_cast<int>(gables.size());
}

double skeleton_depth(const SkeletonFace& face, const dvec2& p) {
  const dvec2 d = glm::normalize(face.b - face.a);
  return glm::dot(dvec2(-d.y, d.x), p - face.a);
}

}  // namespace aeoss
