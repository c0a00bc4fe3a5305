// Hipped, pyramidal and gabled roofs over convex footprints that are not rectangles
// (shapes.hpp's add_convex_roof_building), against the rectangle's hand-built hip roof and
// against the roof's definition: eave + slope × the distance to the nearest side.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "scene/model_book.hpp"
#include "scene/shapes.hpp"
#include "scene/solid_builder.hpp"
#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

const FourTones roof_tones{9, 8, 7, 6}, wall_tones{1, 2, 3, 4};

Environment built(const std::function<void(SolidBuilder&, const Placement&)>& add) {
  Environment env;
  SolidBuilder out(env, "h", Layer::solid, SourceLocation{"t.toml", 1, 1}, "source");
  Placement place;
  place.heading = 90.0;  // local x east, y north
  add(out, place);
  out.finish();
  return env;
}

/// Each face as its plane and its sorted corners, rounded to 1e-9 m.
std::multiset<std::vector<long long>> faces_of(const Environment& env) {
  std::multiset<std::vector<long long>> out;
  for (const Face& f : env.faces) {
    std::vector<long long> key;
    auto q = [](double v) { return std::llround(v * 1e9); };
    key.push_back(std::llround(f.normal.x * 1e9));
    key.push_back(std::llround(f.normal.y * 1e9));
    key.push_back(std::llround(f.normal.z * 1e9));
    std::vector<std::array<long long, 3>> corners;
    for (std::uint32_t v : f.vertices)
      corners.push_back({q(env.vertices[v].x), q(env.vertices[v].y), q(env.vertices[v].z)});
    std::sort(corners.begin(), corners.end());
    for (const auto& c : corners) key.insert(key.end(), c.begin(), c.end());
    out.insert(key);
  }
  return out;
}

double nearest_side(const std::vector<dvec2>& outline, const dvec2& p) {
  double d = 1e300;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const dvec2 a = outline[i], b = outline[(i + 1) % outline.size()];
    const dvec2 e = glm::normalize(b - a);
    d = std::min(d, e.x * (p.y - a.y) - e.y * (p.x - a.x));
  }
  return d;
}

/// The roof's height over (x, y): the highest face plane through that vertical line
/// among the upward faces whose outline holds the point.
double roof_at(const Environment& env, const dvec2& p) {
  double z = -1e300;
  for (const Face& f : env.faces) {
    if (f.normal.z <= 1e-9) continue;
    bool in = true;
    for (std::size_t i = 0; i < f.vertices.size() && in; ++i) {
      const dvec3 a = env.vertices[f.vertices[i]];
      const dvec3 b = env.vertices[f.vertices[(i + 1) % f.vertices.size()]];
      in = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= -1e-9;
    }
    if (in) z = std::max(z, (f.offset - f.normal.x * p.x - f.normal.y * p.y) / f.normal.z);
  }
  return z;
}

}  // namespace

TEST_CASE("a hipped convex roof on a rectangle is the hand-built hip roof", "[roof]") {
  // 20 x 10, eave 4, rise 3: the ridge is 20 − 10 = 10 long, at 7.
  const std::vector<dvec2> rect = {{-10, -5}, {10, -5}, {10, 5}, {-10, 5}};
  CHECK(convex_roof_reach(rect, ConvexRoof::hipped) == Approx(5.0));
  CHECK(convex_roof_reach(rect, ConvexRoof::pyramidal) == Approx(5.0));
  const Environment general = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, rect, ConvexRoof::hipped, 4.0, 3.0, roof_tones,
                             wall_tones);
  });
  const Environment hand = built([&](SolidBuilder& out, const Placement& place) {
    Placement along = place;
    along.heading = 90.0;  // the hip building's length along local x: east
    add_hip_building(out, along, 20.0, 10.0, 4.0, 7.0, 10.0, roof_tones, wall_tones);
  });
  CHECK(general.faces.size() == 9);
  CHECK(faces_of(general) == faces_of(hand));
  // Pyramidal: four triangles to the centre, as the hand-built roof with no ridge.
  const Environment pyramid = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, rect, ConvexRoof::pyramidal, 4.0, 3.0, roof_tones,
                             wall_tones);
  });
  const Environment hand_pyramid = built([&](SolidBuilder& out, const Placement& place) {
    add_hip_building(out, place, 20.0, 10.0, 4.0, 7.0, 0.0, roof_tones, wall_tones);
  });
  CHECK(faces_of(pyramid) == faces_of(hand_pyramid));
}

TEST_CASE("a hipped convex roof is the lower envelope of its sides' planes", "[roof]") {
  const double pi = std::acos(-1.0);
  std::vector<dvec2> hexagon;
  for (int k = 0; k < 6; ++k)
    hexagon.push_back({8.0 * std::cos(k * pi / 3), 8.0 * std::sin(k * pi / 3)});
  // A trapezoid, a skewed quadrilateral, a pentagon with a corner on a straight side
  // (dropped), and the hexagon.
  const std::vector<std::vector<dvec2>> outlines = {
      {{0, 0}, {30, 0}, {22, 12}, {6, 12}},
      {{0, 0}, {18, 3}, {21, 14}, {-2, 10}},
      {{0, 0}, {10, 0}, {20, 0}, {24, 9}, {10, 16}, {-3, 8}},
      hexagon};
  for (std::size_t s = 0; s < outlines.size(); ++s) {
    INFO("outline " << s);
    const std::vector<dvec2>& outline = outlines[s];
    const double eave = 5.0, rise = 4.0;
    const Environment env = built([&](SolidBuilder& out, const Placement& place) {
      add_convex_roof_building(out, place, outline, ConvexRoof::hipped, eave, rise, roof_tones,
                               wall_tones);
    });
    REQUIRE(env.objects.size() == 1);
    CHECK(closed(env, 0));
    CHECK(convex_outward(env, 0));
    // The reach: the largest nearest-side distance, from a fine grid over the outline.
    double reach = 0.0;
    dvec2 lo(1e300), hi(-1e300);
    for (const dvec2& p : outline) lo = glm::min(lo, p), hi = glm::max(hi, p);
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 400; ++j) {
        const dvec2 p = lo + (hi - lo) * dvec2(i / 400.0, j / 400.0);
        reach = std::max(reach, nearest_side(outline, p));
      }
    // (the grid's step is under 0.07 m, so the grid's best is within that of the reach)
    CHECK(convex_roof_reach(outline, ConvexRoof::hipped) >= reach - 1e-9);
    CHECK(convex_roof_reach(outline, ConvexRoof::hipped) <= reach + 0.07);
    const double slope = rise / convex_roof_reach(outline, ConvexRoof::hipped);
    double top = 0.0;
    for (const dvec3& v : env.vertices) top = std::max(top, v.z);
    CHECK(top == Approx(eave + rise).margin(1e-9));
    // Over points inside, the roof is eave + slope × the nearest side's distance.
    int inside = 0;
    for (int i = 1; i < 40; ++i)
      for (int j = 1; j < 40; ++j) {
        const dvec2 p = lo + (hi - lo) * dvec2(i / 40.0, j / 40.0);
        const double d = nearest_side(outline, p);
        if (d <= 1e-6) continue;
        ++inside;
        CHECK(roof_at(env, p) == Approx(eave + slope * d).margin(1e-6));
      }
    CHECK(inside > 100);
  }
  // The hexagon's roof is a hexagonal pyramid: its apex over the centre, the reach the
  // apothem 8 cos 30°.
  CHECK(convex_roof_reach(hexagon, ConvexRoof::hipped) == Approx(8.0 * std::cos(pi / 6)));
  const Environment hex = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, hexagon, ConvexRoof::hipped, 5.0, 4.0, roof_tones,
                             wall_tones);
  });
  CHECK(hex.faces.size() == 1 + 6 + 6);
  CHECK(roof_at(hex, {0.0, 0.0}) == Approx(9.0).margin(1e-9));
}

TEST_CASE("a pyramidal convex roof meets at one apex over the centroid", "[roof]") {
  const std::vector<dvec2> trapezoid = {{0, 0}, {30, 0}, {23, 12}, {7, 12}};
  // Centroid of the trapezoid: x = 15 by symmetry, y = h (b1 + 2 b2) / (3 (b1 + b2)).
  const double cy = 12.0 * (30.0 + 2.0 * 16.0) / (3.0 * 46.0);
  // Its distance to the slanted side through (0, 0) and (7, 12).
  const double to_slant = (12.0 * 15.0 - 7.0 * cy) / std::hypot(7.0, 12.0);
  CHECK(convex_roof_reach(trapezoid, ConvexRoof::pyramidal) ==
        Approx(std::min({cy, 12.0 - cy, to_slant})));
  const Environment env = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, trapezoid, ConvexRoof::pyramidal, 3.0, 2.5, roof_tones,
                             wall_tones);
  });
  CHECK(closed(env, 0));
  CHECK(convex_outward(env, 0));
  CHECK(env.faces.size() == 1 + 4 + 4);
  int apex = 0;
  for (const dvec3& v : env.vertices)
    if (v.z > 3.0 + 1e-9) {
      ++apex;
      CHECK(v.x == Approx(15.0));
      CHECK(v.y == Approx(cy));
      CHECK(v.z == Approx(5.5));
    }
  CHECK(apex == 1);
}

TEST_CASE("a gabled convex roof: the hand-built gable on a rectangle, an envelope elsewhere",
          "[roof]") {
  // On a rectangle 20 x 10 (the ridge along the 20 m sides), the hand-built gable roof.
  const std::vector<dvec2> rect = {{-10, -5}, {10, -5}, {10, 5}, {-10, 5}};
  CHECK(convex_roof_reach(rect, ConvexRoof::gabled) == Approx(5.0));
  const Environment general = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, rect, ConvexRoof::gabled, 4.0, 3.0, roof_tones,
                             wall_tones);
  });
  const Environment hand = built([&](SolidBuilder& out, const Placement& place) {
    add_gable_building(out, place, 20.0, 10.0, 4.0, 7.0, roof_tones, wall_tones);
  });
  CHECK(general.faces.size() == 7);
  CHECK(faces_of(general) == faces_of(hand));
  // Started at a short side, the ridge still runs along the long sides.
  const std::vector<dvec2> turned = {{10, -5}, {10, 5}, {-10, 5}, {-10, -5}};
  const Environment again = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, turned, ConvexRoof::gabled, 4.0, 3.0, roof_tones,
                             wall_tones);
  });
  CHECK(faces_of(again) == faces_of(hand));
  // A skewed quadrilateral: the roof over each point is the eave + slope × the distance
  // to the nearer of the two long sides (the first and third here), and the two short
  // sides' walls are gables up to it.
  const std::vector<dvec2> quad = {{0, 0}, {24, 2}, {22, 11}, {1, 9}};
  auto long_side = [&](const dvec2& p) {
    double d = 1e300;
    for (std::size_t i : {0u, 2u}) {
      const dvec2 a = quad[i], e = glm::normalize(quad[(i + 1) % 4] - a);
      d = std::min(d, e.x * (p.y - a.y) - e.y * (p.x - a.x));
    }
    return d;
  };
  const double eave = 3.0, rise = 2.0;
  const Environment env = built([&](SolidBuilder& out, const Placement& place) {
    add_convex_roof_building(out, place, quad, ConvexRoof::gabled, eave, rise, roof_tones,
                             wall_tones);
  });
  CHECK(closed(env, 0));
  CHECK(convex_outward(env, 0));
  int roofs = 0, gables = 0;
  for (const Face& f : env.faces) {
    roofs += f.tones.day_bright == roof_tones.day_bright;
    gables += std::abs(f.normal.z) < 1e-12 && f.vertices.size() == 5;
  }
  CHECK(roofs == 2);
  CHECK(gables == 2);
  const double slope = rise / convex_roof_reach(quad, ConvexRoof::gabled);
  int inside = 0;
  for (int i = 1; i < 40; ++i)
    for (int j = 1; j < 40; ++j) {
      const dvec2 p(24.0 * i / 40.0, 11.0 * j / 40.0);
      if (nearest_side(quad, p) <= 1e-6) continue;
      ++inside;
      CHECK(roof_at(env, p) == Approx(eave + slope * long_side(p)).margin(1e-6));
    }
  CHECK(inside > 100);
  // Gabled needs four corners; a fifth on a straight side is dropped first.
  CHECK(!convex_roof_fits({{0, 0}, {10, 0}, {12, 6}, {5, 10}, {-2, 6}}, ConvexRoof::gabled));
  CHECK(convex_roof_fits({{0, 0}, {5, 0}, {10, 0}, {10, 6}, {0, 6}}, ConvexRoof::gabled));
  CHECK(convex_roof_fits({{0, 0}, {10, 0}, {12, 6}, {5, 10}, {-2, 6}}, ConvexRoof::hipped));
}

TEST_CASE("random convex footprints: every roof is a closed convex solid", "[roof]") {
  // Corners at sorted random angles on ellipses of every size and up to 40:1 across,
  // three to forty of them; rises from a hair to 25 m (steep on the slivers).
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);
  };
  const double pi = std::acos(-1.0);
  int built_count = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 3 + static_cast<int>(uniform() * 38);
    const double a = 0.5 + uniform() * 200.0, b = a / (1.0 + uniform() * 39.0);
    const double turn = uniform() * pi;
    std::vector<double> angles;
    for (int k = 0; k < n; ++k) angles.push_back(uniform() * 2.0 * pi);
    std::sort(angles.begin(), angles.end());
    std::vector<dvec2> outline;
    for (double t : angles) {
      const dvec2 e(a * std::cos(t), b * std::sin(t));
      const dvec2 p(e.x * std::cos(turn) - e.y * std::sin(turn),
                    e.x * std::sin(turn) + e.y * std::cos(turn));
      // Corners closer than a millimetre are one (footprints reject repeated corners).
      if (outline.empty() ||
          (glm::length(p - outline.back()) > 1e-3 && glm::length(p - outline.front()) > 1e-3))
        outline.push_back(p);
    }
    if (outline.size() < 3 || std::abs(twice_signed_area(outline)) < 1e-6) continue;
    const double rise = 0.01 + uniform() * 25.0;
    for (const ConvexRoof kind : {ConvexRoof::hipped, ConvexRoof::pyramidal, ConvexRoof::gabled}) {
      if (!convex_roof_fits(outline, kind)) continue;
      INFO("trial " << trial << " kind " << static_cast<int>(kind) << " corners " << outline.size()
                    << " a " << a << " b " << b << " rise " << rise);
      Environment env;
      REQUIRE_NOTHROW(env = built([&](SolidBuilder& out, const Placement& place) {
                        add_convex_roof_building(out, place, outline, kind, 3.0, rise, roof_tones,
                                                 wall_tones);
                      }));
      REQUIRE(env.objects.size() == 1);
      CHECK(closed(env, 0));
      CHECK(convex_outward(env, 0));
      double top = 0.0;
      for (const dvec3& v : env.vertices) top = std::max(top, v.z);
      CHECK(top == Approx(3.0 + rise).margin(1e-6));
      ++built_count;
    }
  }
  CHECK(built_count > 1000);
}
