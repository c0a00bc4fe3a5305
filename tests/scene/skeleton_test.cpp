#include "scene/skeleton.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "scene/shapes.hpp"

using namespace aeoss;

namespace {

bool inside(const std::vector<dvec2>& poly, const dvec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
        p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

double segment_distance(const dvec2& p, const dvec2& a, const dvec2& b) {
  const dvec2 d = b - a;
  const double t = std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0);
  return glm::length(p - (a + t * d));
}

/// The L-infinity distance from p to an axis-parallel segment.
double chebyshev_distance(const dvec2& p, const dvec2& a, const dvec2& b) {
  auto gap = [](double x, double lo, double hi) { return x < lo ? lo - x : x > hi ? x - hi : 0.0; };
  if (a.y == b.y)
    return std::max(std::abs(p.y - a.y), gap(p.x, std::min(a.x, b.x), std::max(a.x, b.x)));
  return std::max(std::abs(p.x - a.x), gap(p.y, std::min(a.y, b.y), std::max(a.y, b.y)));
}

/// The roof depth at p: the depth in the face that holds it (nullopt: none holds it).
std::optional<double> depth_at(const StraightSkeleton& s, const dvec2& p) {
  for (const SkeletonFace& f : s.faces)
    if (f.points.size() >= 3 && inside(f.points, p)) return skeleton_depth(f, p);
  return std::nullopt;
}

dvec2 random_inside(const std::vector<dvec2>& polygon, std::mt19937& rng) {
  dvec2 lo = polygon[0], hi = polygon[0];
  for (const dvec2& q : polygon) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  std::uniform_real_distribution<double> x(lo.x, hi.x), y(lo.y, hi.y);
  for (;;) {
    const dvec2 p(x(rng), y(rng));
    if (inside(polygon, p)) return p;
  }
}

/// Orthogonal outlines, counter-clockwise, from random sizes: L, T, U, a plus and a
/// staircase.
std::vector<dvec2> orthogonal(int kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(2.0, 12.0);
  const double a = u(rng), b = u(rng), c = u(rng), d = u(rng), e = u(rng), f = u(rng);
  switch (kind) {
    case 0:  // L
      return {{0, 0}, {a + b, 0}, {a + b, c}, {a, c}, {a, c + d}, {0, c + d}};
    case 1:  // T
      return {{a, 0},     {a + b, 0}, {a + b, c}, {a + b + d, c}, {a + b + d, c + e},
              {0, c + e}, {0, c},     {a, c}};
    case 2:  // U
      return {{0, 0},     {a + b + c, 0}, {a + b + c, d + e}, {a + b, d + e},
              {a + b, d}, {a, d},         {a, d + e},         {0, d + e}};
    case 3:  // plus
      return {{a, 0},
              {a + b, 0},
              {a + b, c},
              {a + b + d, c},
              {a + b + d, c + e},
              {a + b, c + e},
              {a + b, c + e + f},
              {a, c + e + f},
              {a, c + e},
              {0, c + e},
              {0, c},
              {a, c}};
    default: {  // a staircase of four steps
      std::vector<dvec2> p{{0, 0}};
      double x = 0, y = 0;
      for (int k = 0; k < 4; ++k) {
        x += u(rng);
        p.emplace_back(x, y);
        y += u(rng);
        p.emplace_back(x, y);
      }
      p.emplace_back(0, y);
      return p;
    }
  }
}

/// Star-shaped outlines about the origin: `corners` angles, random radii.
std::vector<dvec2> star(int corners, std::mt19937& rng) {
  std::uniform_real_distribution<double> r(3.0, 20.0), jitter(-0.3, 0.3);
  std::vector<dvec2> p;
  for (int k = 0; k < corners; ++k) {
    const double t = 2 * pi * (k + 0.5 + jitter(rng)) / corners;
    const double radius = r(rng);
    p.emplace_back(radius * std::cos(t), radius * std::sin(t));
  }
  return p;
}

}  // namespace

TEST_CASE("straight skeleton of a rectangle: two hips and a ridge", "[scene][skeleton]") {
  // 10 x 4, turned 30 degrees and moved: the ridge is 6 long, 2 deep, over the centre line.
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  auto at = [&](double x, double y) { return dvec2(7 + c * x - s * y, -3 + s * x + c * y); };
  const std::vector<dvec2> rect{at(0, 0), at(10, 0), at(10, 4), at(0, 4)};
  const auto sk = straight_skeleton(rect);
  REQUIRE(sk);
  CHECK(sk->reach == Approx(2.0));
  REQUIRE(sk->faces.size() == 4);
  CHECK(sk->faces[0].points.size() == 4);  // the long sides' trapezoids
  CHECK(sk->faces[2].points.size() == 4);
  CHECK(sk->faces[1].points.size() == 3);  // the short sides' triangles
  CHECK(sk->faces[3].points.size() == 3);
  CHECK(glm::length(sk->faces[0].points[2] - at(8, 2)) < 1e-9);
  CHECK(glm::length(sk->faces[0].points[3] - at(2, 2)) < 1e-9);
  CHECK(glm::length(sk->faces[1].points[2] - at(8, 2)) < 1e-9);
  CHECK(glm::length(sk->faces[3].points[2] - at(2, 2)) < 1e-9);
}

TEST_CASE("straight skeleton of an L: the valley from the inner corner", "[scene][skeleton]") {
  // Arms 4 wide: ridges along both arms' centre lines meet at (2, 2), where the valley
  // from the inner corner (4, 4) ends.
  const std::vector<dvec2> l{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  const auto sk = straight_skeleton(l);
  REQUIRE(sk);
  CHECK(sk->reach == Approx(2.0));
  REQUIRE(sk->faces.size() == 6);
  // The inner corner's two sides: (10,4)-(4,4) and (4,4)-(4,10), each a trapezoid up to
  // its arm's ridge.
  const std::vector<dvec2> two{{10, 4}, {4, 4}, {2, 2}, {8, 2}};
  const std::vector<dvec2> three{{4, 4}, {4, 10}, {2, 8}, {2, 2}};
  REQUIRE(sk->faces[2].points.size() == 4);
  REQUIRE(sk->faces[3].points.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(glm::length(sk->faces[2].points[k] - two[k]) < 1e-9);
    CHECK(glm::length(sk->faces[3].points[k] - three[k]) < 1e-9);
  }
}

TEST_CASE("straight skeleton of convex outlines: depth is the distance to the nearest side line",
          "[scene][skeleton]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0, 2 * pi), axis(2.0, 30.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 12;
    std::vector<double> t(static_cast<std::size_t>(n));
    for (double& v : t) v = angle(rng);
    std::sort(t.begin(), t.end());
    const double ax = axis(rng), ay = axis(rng);
    std::vector<dvec2> poly;
    for (double v : t) poly.emplace_back(ax * std::cos(v), ay * std::sin(v));
    // Keep strictly convex corners only (points on an ellipse in angle order are).
    const auto sk = straight_skeleton(poly);
    INFO("trial " << trial << ", " << n << " corners");
    REQUIRE(sk);
    double deepest = 0;
    for (int k = 0; k < 40; ++k) {
      const dvec2 p = random_inside(poly, rng);
      double nearest = 1e300;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const dvec2 d = glm::normalize(poly[(i + 1) % poly.size()] - poly[i]);
        nearest = std::min(nearest, glm::dot(dvec2(-d.y, d.x), p - poly[i]));
      }
      deepest = std::max(deepest, nearest);
      const auto depth = depth_at(*sk, p);
      if (depth) CHECK(*depth == Approx(nearest).margin(1e-9));
    }
    CHECK(sk->reach >= deepest - 1e-9);
  }
}

TEST_CASE(
    "straight skeleton of orthogonal outlines: depth is the L-infinity distance to the "
    "outline",
    "[scene][skeleton]") {
  // For an outline of axis-parallel sides, moving the sides inward at unit speed is
  // eroding it by a square: a point is reached when the largest square about it that
  // fits has half-side its depth.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 500; ++trial) {
    const std::vector<dvec2> poly = orthogonal(trial % 5, rng);
    const auto sk = straight_skeleton(poly);
    INFO("trial " << trial << ", kind " << trial % 5);
    REQUIRE(sk);
    int found = 0;
    for (int k = 0; k < 40; ++k) {
      const dvec2 p = random_inside(poly, rng);
      double expected = 1e300;
      for (std::size_t i = 0; i < poly.size(); ++i)
        expected = std::min(expected, chebyshev_distance(p, poly[i], poly[(i + 1) % poly.size()]));
      const auto depth = depth_at(*sk, p);
      if (!depth) continue;
      ++found;
      CHECK(*depth == Approx(expected).margin(1e-9));
    }
    CHECK(found >= 38);  // all but points on a face's border
  }
}

TEST_CASE(
    "straight skeleton of star-shaped outlines: one continuous roof, never deeper than "
    "the distance to the outline",
    "[scene][skeleton]") {
  std::mt19937 rng(3);
  int built = 0;
  const int trials = 400;
  for (int trial = 0; trial < trials; ++trial) {
    const std::vector<dvec2> poly = star(5 + trial % 20, rng);
    const auto sk = straight_skeleton(poly);
    if (!sk) continue;
    ++built;
    INFO("trial " << trial);
    // Where faces share a corner, their planes agree: the roof has no step.
    for (const SkeletonFace& f : sk->faces)
      for (const dvec2& q : f.points) {
        const double h = skeleton_depth(f, q);
        CHECK(h >= -1e-9);
        double boundary = 1e300;
        for (std::size_t i = 0; i < poly.size(); ++i)
          boundary = std::min(boundary, segment_distance(q, poly[i], poly[(i + 1) % poly.size()]));
        CHECK(h <= boundary + 1e-7);
        for (const SkeletonFace& g : sk->faces)
          for (const dvec2& r : g.points)
            if (glm::length(r - q) < 1e-9) CHECK(skeleton_depth(g, r) == Approx(h).margin(1e-7));
      }
  }
  CHECK(built == trials);
}

TEST_CASE(
    "straight skeleton with holes: depth is the L-infinity distance to the outline or a "
    "hole; the roof continuous",
    "[scene][skeleton]") {
  // Courtyards: a rectangle with one or two rectangular holes (clockwise), placed at
  // random; for axis-parallel sides the depth is the L-infinity distance to the nearest
  // side of any ring, holes included.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto rect_cw = [](double x0, double y0, double x1, double y1) {
    return std::vector<dvec2>{{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}};
  };
  int built = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double w = 20 + 30 * u(rng), h = 20 + 30 * u(rng);
    const std::vector<dvec2> outline{{0, 0}, {w, 0}, {w, h}, {0, h}};
    std::vector<std::vector<dvec2>> holes;
    // One hole, or two side by side, each at least 2 from the outline and each other.
    const int count = 1 + trial % 2;
    const double slot = (w - 2.0) / count;
    for (int k = 0; k < count; ++k) {
      const double x0 = 2.0 + k * slot + u(rng) * (slot - 6.0) * 0.5;
      const double x1 = x0 + 2.0 + u(rng) * (2.0 + k * slot + slot - 2.0 - x0 - 2.0);
      const double y0 = 2.0 + u(rng) * (h - 8.0) * 0.5;
      const double y1 = y0 + 2.0 + u(rng) * (h - 2.0 - y0 - 2.0);
      holes.push_back(rect_cw(x0, y0, x1, y1));
    }
    INFO("trial " << trial);
    const auto sk = straight_skeleton(outline, holes);
    REQUIRE(sk);
    ++built;
    std::vector<std::vector<dvec2>> rings{outline};
    rings.insert(rings.end(), holes.begin(), holes.end());
    int found = 0;
    for (int k = 0; k < 40; ++k) {
      dvec2 p = random_inside(outline, rng);
      bool in_hole = false;
      for (const auto& hole : holes) in_hole |= inside(hole, p);
      if (in_hole) continue;
      double expected = 1e300;
      for (const auto& ring : rings)
        for (std::size_t i = 0; i < ring.size(); ++i)
          expected =
              std::min(expected, chebyshev_distance(p, ring[i], ring[(i + 1) % ring.size()]));
      const auto depth = depth_at(*sk, p);
      if (!depth) continue;
      ++found;
      CHECK(*depth == Approx(expected).margin(1e-9));
    }
    CHECK(found > 0);
    // One face per side of every ring.
    CHECK(sk->faces.size() == 4 + 4 * holes.size());
  }
  CHECK(built == 300);

  // A hexagon with a triangular hole, off centre: faces that share a corner agree on
  // its depth, and none is deeper than the distance to the nearest ring.
  std::vector<dvec2> hexagon;  // counter-clockwise
  for (int k = 0; k < 6; ++k)
    hexagon.emplace_back(20 * std::cos(k * pi / 3), 20 * std::sin(k * pi / 3));
  std::vector<dvec2> triangle{{-2, 2}, {6, -3}, {-4, -5}};  // clockwise
  const auto sk = straight_skeleton(hexagon, {triangle});
  REQUIRE(sk);
  CHECK(sk->faces.size() == 9);
  for (const SkeletonFace& f : sk->faces)
    for (const dvec2& q : f.points) {
      const double h = skeleton_depth(f, q);
      double boundary = 1e300;
      for (const std::vector<dvec2>* ring : {&hexagon, &triangle})
        for (std::size_t i = 0; i < ring->size(); ++i)
          boundary =
              std::min(boundary, segment_distance(q, (*ring)[i], (*ring)[(i + 1) % ring->size()]));
      CHECK(h <= boundary + 1e-7);
      for (const SkeletonFace& g : sk->faces)
        for (const dvec2& r : g.points)
          if (glm::length(r - q) < 1e-9) CHECK(skeleton_depth(g, r) == Approx(h).margin(1e-7));
    }
  // A hole wound the wrong way is refused.
  CHECK(!straight_skeleton(hexagon, {{{-2, 2}, {-4, -5}, {6, -3}}}));
}

TEST_CASE("gables at the ends of wings: the ridge runs out to the end walls", "[scene][skeleton]") {
  // The 10 x 4 rectangle: both short sides become gables, and the long sides' faces are
  // rectangles up to the ridge, which now runs the whole length at depth 2.
  std::vector<dvec2> rect{{0, 0}, {10, 0}, {10, 4}, {0, 4}};
  auto sk = straight_skeleton(rect);
  REQUIRE(sk);
  CHECK(make_gables(*sk) == 2);
  REQUIRE(sk->faces.size() == 2);
  CHECK(sk->faces[0].side == 0);
  CHECK(sk->faces[1].side == 2);
  const std::vector<dvec2> bottom{{0, 0}, {10, 0}, {10, 2}, {0, 2}};
  REQUIRE(sk->faces[0].points.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(glm::length(sk->faces[0].points[k] - bottom[k]) < 1e-9);
  CHECK(sk->sides.size() == 4);  // every side, gables too, for the walls

  // An L with 4 m arms: its two wing ends become gables; the inner corner's valley stays.
  std::vector<dvec2> ell{{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  sk = straight_skeleton(ell);
  REQUIRE(sk);
  CHECK(make_gables(*sk) == 2);
  REQUIRE(sk->faces.size() == 4);
  const std::vector<dvec2> inner{{10, 4}, {4, 4}, {2, 2}, {10, 2}};
  REQUIRE(sk->faces[1].side == 2);
  REQUIRE(sk->faces[1].points.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(glm::length(sk->faces[1].points[k] - inner[k]) < 1e-9);
  // Every face keeps its plane: each corner's depth is its distance from the face's side.
  for (const SkeletonFace& f : sk->faces)
    for (const dvec2& q : f.points) CHECK(skeleton_depth(f, q) <= 2.0 + 1e-9);

  // The orthogonal outlines: wing ends as counted by hand (T 3, U 2, plus 4, L 2), and
  // every face still tiles: the faces' areas add up to the outline's.
  std::mt19937 rng(21);
  const int expected[] = {2, 3, 2, 4};
  int all_ends[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 200; ++trial) {
    const int kind = trial % 4;
    const std::vector<dvec2> poly = orthogonal(kind, rng);
    auto s = straight_skeleton(poly);
    INFO("trial " << trial << ", kind " << kind);
    REQUIRE(s);
    const int gables = make_gables(*s);
    // A wing shorter than it is wide ends in a hip against the other wing, not a gable:
    // count only what the random sizes allow, but never more than the wing ends.
    CHECK(gables <= expected[kind]);
    all_ends[kind] += gables == expected[kind];
    double area = 0.0;
    for (const SkeletonFace& f : s->faces) area += twice_signed_area(f.points);
    // Each gable took its triangle's area: what the faces lost, the gables' halves
    // between the two faces beside them gained.
    CHECK(area == Approx(twice_signed_area(poly)).epsilon(1e-9));
    CHECK(s->faces.size() == poly.size() - static_cast<std::size_t>(gables));
  }
  // Of the 50 outlines of each kind, most have every wing end a gable.
  for (int kind = 0; kind < 4; ++kind) {
    INFO("kind " << kind << ": " << all_ends[kind] << " of 50 with every wing end a gable");
    CHECK(all_ends[kind] >= 40);  // measured: 50, 43, 50 and 49
  }

  // No wing, no gable: a convex pentagon's faces stay as they are.
  std::vector<dvec2> pentagon{{0, 0}, {10, 0}, {14, 8}, {5, 14}, {-4, 8}};
  sk = straight_skeleton(pentagon);
  REQUIRE(sk);
  CHECK(make_gables(*sk) == 0);
  CHECK(sk->faces.size() == 5);
}
