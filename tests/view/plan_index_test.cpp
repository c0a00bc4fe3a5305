// The bucket index over rectangles in plan that the view stage uses to place objects on
// a terrain of many tiles: every query gives, in ascending order and before the given
// place, at least every rectangle that meets it within the callers' tolerance, checked
// against a loop over all of them; on a grid of tiles, with wide rectangles and
// rectangles within and beyond it and rectangles that are not finite, and with queries
// inside, across, beside and beyond.
#include "view/plan_index.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace aeoss;

namespace {

constexpr double eps = 1e-6;  // the view stage's tolerance; the index is padded by 4 eps

bool meets(const dvec2& lo, const dvec2& hi, const dvec2& qlo, const dvec2& qhi) {
  return lo.x <= qhi.x + eps && qlo.x <= hi.x + eps && lo.y <= qhi.y + eps && qlo.y <= hi.y + eps;
}

}  // namespace

TEST_CASE("plan index: every rectangle that meets a query is found, in order", "[view]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<dvec2> lo, hi;
  // A 24 × 24 grid of 160 m tiles (some cut short at the east and north edges), wide
  // rectangles across it and beyond it (a surround), wide ones within it, a few odd
  // sizes, one empty (infinite) rectangle.
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) {
      lo.emplace_back(1000.0 + 160.0 * i, -2000.0 + 160.0 * j);
      hi.emplace_back(1000.0 + 160.0 * (i + 1) - (i == 23 ? 70.0 : 0.0),
                      -2000.0 + 160.0 * (j + 1) - (j == 23 ? 30.0 : 0.0));
    }
  for (int k = 0; k < 8; ++k) {
    lo.emplace_back(-30000.0 + 7000.0 * k, -30000.0);
    hi.emplace_back(-23000.0 + 7000.0 * k, 30000.0);
  }
  for (int k = 0; k < 3; ++k) {  // wide, within the grid
    lo.emplace_back(1500.0 + 500.0 * k, -1800.0);
    hi.emplace_back(3400.0 + 500.0 * k, -1700.0 + 900.0 * k);
  }
  for (int k = 0; k < 40; ++k) {
    const dvec2 a(1000.0 + 3840.0 * unit(rng), -2000.0 + 3840.0 * unit(rng));
    lo.push_back(a), hi.push_back(a + dvec2(400.0 * unit(rng), 20.0 * unit(rng)));
  }
  lo.emplace_back(std::numeric_limits<double>::infinity());
  hi.emplace_back(-std::numeric_limits<double>::infinity());
  // The buckets are the median side wide (160 m) and start half a bucket and the pad
  // west and south of the westmost and southmost small rectangle's corner (1000, -2000):
  // edges at x = 920 - 4e-6 + 160 k. Rectangles ending 4e-7 m short of such an edge, each
  // with a query starting 1e-7 m beyond it (so within the tolerance of the rectangle):
  // they share a bucket only through the pad.
  std::vector<std::pair<dvec2, dvec2>> beside;
  for (int k = 1; k < 24; ++k) {
    const double edge = (1000.0 - (0.5 * 160.0 + 4.0 * eps)) + 160.0 * k;
    const double y = -2000.0 + 160.0 * k + 40.0;
    lo.emplace_back(edge - 10.0, y), hi.emplace_back(edge - 4e-7, y + 10.0);
    beside.push_back({dvec2(edge + 1e-7, y + 2.0), dvec2(edge + 3.0, y + 4.0)});
  }
  const std::size_t n = lo.size();
  PlanIndex index(lo, hi, 4.0 * eps);
  REQUIRE(index.used());

  std::vector<std::uint32_t> out;
  int answered = 0, found = 0;
  for (int q = 0; q < 4000 + static_cast<int>(beside.size()); ++q) {
    dvec2 qlo, qhi;
    if (q >= 4000) {
      qlo = beside[static_cast<std::size_t>(q - 4000)].first;
      qhi = beside[static_cast<std::size_t>(q - 4000)].second;
    } else if (q % 4 == 0) {
      // Just beside a rectangle: touching it within the tolerance, or a hair beyond.
      const std::size_t t = static_cast<std::size_t>(unit(rng) * 576.0);
      const double gap = (q % 8 == 0 ? 0.5 : 1.5) * eps;
      qlo = dvec2(hi[t].x + gap, lo[t].y + 10.0 * unit(rng));
      qhi = qlo + dvec2(5.0 * unit(rng), 5.0 * unit(rng));
    } else {
      // Anywhere about the grid, small or large, some beyond it.
      const dvec2 a(-500.0 + 6000.0 * unit(rng), -3500.0 + 6000.0 * unit(rng));
      const double size = std::pow(10.0, 3.5 * unit(rng));
      qlo = a, qhi = a + dvec2(size * unit(rng), size * unit(rng));
    }
    const std::size_t end =
        q % 3 == 0 || q >= 4000 ? n : static_cast<std::size_t>(unit(rng) * static_cast<double>(n));
    if (!index.gather(qlo, qhi, end, out)) continue;
    ++answered;
    for (std::size_t k = 0; k < out.size(); ++k) {
      CHECK(out[k] < end);
      if (k > 0) CHECK(out[k - 1] < out[k]);
    }
    std::vector<char> listed(n, 0);
    for (const std::uint32_t p : out) listed[p] = 1;
    for (std::size_t p = 0; p < end; ++p)
      if (meets(lo[p], hi[p], qlo, qhi)) {
        ++found;
        if (!listed[p]) FAIL_CHECK("place " << p << " meets the query but is not given");
      }
  }
  // The index answered most queries (the rest, too wide, fall back to a loop) and found
  // many rectangles: the checks above are not vacuous.
  CHECK(answered > 2500);
  CHECK(found > 5000);
}

TEST_CASE("plan index: few rectangles, or none of one size, are not indexed", "[view]") {
  std::vector<dvec2> lo(100, dvec2(0.0)), hi(100, dvec2(1.0));
  PlanIndex few(lo, hi, 4.0 * eps);
  CHECK_FALSE(few.used());
  std::vector<std::uint32_t> out;
  CHECK_FALSE(few.gather(dvec2(0.0), dvec2(1.0), 100, out));
  // Points (no side): no bucket size.
  std::vector<dvec2> points(300, dvec2(5.0));
  PlanIndex flat(points, points, 4.0 * eps);
  CHECK_FALSE(flat.used());
}
