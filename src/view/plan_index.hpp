#pragma once
/// A bucket grid over rectangles in plan, for the rectangles that may meet a query
/// rectangle without a loop over all of them (the view stage's placing of objects on
/// a terrain of many tiles).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/math.hpp"

namespace aeoss {

/// Rectangles in plan, by place (in the view stage, the terrain clusters' bounds in
/// the terrain's order), in the buckets of a uniform grid. A query gives a superset of
/// the places before a given one whose rectangles meet the query's within a tolerance
/// below `pad` (the view stage's is a quarter of it): each rectangle is entered widened
/// by `pad`, so that it meets the query where the test within the tolerance passes, and
/// a bucket's index is monotone in the coordinate, so rectangles that meet share a
/// bucket. The caller tests each place found. The grid spans the rectangles no wider
/// than `wide` buckets; a wider one is entered in the buckets its part over the grid
/// meets, and also given by every query reaching beyond the grid if it does; one not
/// finite is given by every query.
class PlanIndex {
 public:
  /// Over `lo`/`hi` (n rectangles), buckets the size of their median side; not used
  /// for fewer than `least` rectangles, or where the grid would have more than 4 n + 64
  /// buckets.
  PlanIndex(const std::vector<dvec2>& lo, const std::vector<dvec2>& hi, double pad)
      : PlanIndex(
            lo.size(), [&](std::size_t p) { return lo[p]; }, [&](std::size_t p) { return hi[p]; },
            pad) {}

  /// The same over n rectangles read in place: rectangle p is [lo_of(p), hi_of(p)].
  template <class Lo, class Hi>
  PlanIndex(std::size_t n, Lo lo_of, Hi hi_of, double pad) : pad_(pad) {
    if (n < least) return;
    std::vector<double> sides(n);
    for (std::size_t p = 0; p < n; ++p) {
      const dvec2 side = hi_of(p) - lo_of(p);
      sides[p] = std::max(side.x, side.y);
    }
    std::nth_element(sides.begin(), sides.begin() + n / 2, sides.end());
    size_ = sides[n / 2];
    if (!(size_ > 0.0) || !std::isfinite(size_)) return;
    // The grid over the rectangles no wider than `wide` buckets, offset half a bucket
    // so that a rectangle of one bucket's side, widened, meets two buckets a side.
    std::vector<char> small(n);
    dvec2 from(std::numeric_limits<double>::infinity()), to(-from);
    for (std::size_t p = 0; p < n; ++p) {
      const dvec2 lo = lo_of(p), hi = hi_of(p);
      small[p] = std::isfinite(lo.x) && std::isfinite(lo.y) && std::isfinite(hi.x) &&
                 std::isfinite(hi.y) && hi.x - lo.x <= wide * size_ && hi.y - lo.y <= wide * size_;
      if (small[p]) from = glm::min(from, lo), to = glm::max(to, hi);
    }
    if (!(from.x <= to.x)) return;
    origin_ = from - dvec2(0.5 * size_ + pad_);
    const dvec2 cells = glm::floor((to + dvec2(pad_) - origin_) / size_) + 1.0;
    if (!(cells.x * cells.y <= 4.0 * static_cast<double>(n) + 64.0)) return;
    nx_ = static_cast<int>(cells.x), ny_ = static_cast<int>(cells.y);
    // Buckets as one array: counts, then starts, then the places, ascending in each.
    std::vector<std::array<int, 4>> range(n);
    std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    // A wide rectangle goes into the buckets its part over the grid meets, and, where it
    // reaches beyond the grid, into `outside_` too, for queries that reach beyond it; a
    // rectangle not finite into `everywhere_`.
    grid_lo_ = origin_, grid_hi_ = origin_ + dvec2(nx_, ny_) * size_;
    std::size_t entries = 0;
    for (std::size_t p = 0; p < n; ++p) {
      range[p] = {0, 0, -1, -1};
      const dvec2 a = lo_of(p) - dvec2(pad_), b = hi_of(p) + dvec2(pad_);
      if (!(std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(b.x) && std::isfinite(b.y))) {
        everywhere_.push_back(static_cast<std::uint32_t>(p));
        continue;
      }
      if (!small[p] && beyond(a, b)) outside_.push_back(static_cast<std::uint32_t>(p));
      range[p] = buckets(a, b);
      const auto [i0, j0, i1, j1] = range[p];
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) ++count[static_cast<std::size_t>(j) * nx_ + i + 1];
      entries += static_cast<std::size_t>(std::max(0, i1 - i0 + 1) * std::max(0, j1 - j0 + 1));
    }
    if (entries > 16 * n + 1024) return;
    for (std::size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    start_ = count;
    places_.resize(count.back());
    for (std::size_t p = 0; p < n; ++p) {
      const auto [i0, j0, i1, j1] = range[p];
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          places_[count[static_cast<std::size_t>(j) * nx_ + i]++] = static_cast<std::uint32_t>(p);
    }
    stamp_.assign(n, 0);
    used_ = true;
  }

  [[nodiscard]] bool used() const { return used_; }

  /// Into `out`, the places before `end` whose rectangles may meet [lo, hi],
  /// ascending; false (nothing gathered) where the index is not used or the query would
  /// read more than a quarter as many entries as there are places before `end` (then a
  /// loop over them is the cheaper).
  bool gather(dvec2 lo, dvec2 hi, std::size_t end, std::vector<std::uint32_t>& out) {
    out.clear();
    if (!used_) return false;
    const auto [i0, j0, i1, j1] = buckets(lo, hi);
    // The entries the query would read, against the places a loop would visit.
    const bool out_too = beyond(lo, hi);
    std::size_t entries = everywhere_.size() + (out_too ? outside_.size() : 0);
    for (int j = j0; j <= j1; ++j)
      entries += start_[static_cast<std::size_t>(j) * nx_ + i1 + 1] -
                 start_[static_cast<std::size_t>(j) * nx_ + i0];
    if (4 * entries > end) return false;
    if (++mark_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0u), mark_ = 1;
    auto take = [&](std::uint32_t p) {
      if (p < end && stamp_[p] != mark_) stamp_[p] = mark_, out.push_back(p);
    };

    for (const std::uint32_t p : everywhere_) take(p);
    if (out_too)
      for (const std::uint32_t p : outside_) take(p);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t b = static_cast<std::size_t>(j) * nx_ + i;
        for (std::uint32_t k = start_[b]; k < start_[b + 1] && places_[k] < end; ++k)
          take(places_[k]);
      }
    std::sort(out.begin(), out.end());
    return true;
  }

 private:
  static constexpr std::size_t least = 256;
  static constexpr int wide = 8;

  /// Whether [lo, hi] reaches beyond the grid's buckets.
  [[nodiscard]] bool beyond(dvec2 lo, dvec2 hi) const {
    return !(lo.x >= grid_lo_.x && lo.y >= grid_lo_.y && hi.x < grid_hi_.x && hi.y < grid_hi_.y);
  }

  /// The buckets [i0, i1] × [j0, j1] that [lo, hi] meets, clamped to the grid (empty
  /// where it lies beyond it).
  [[nodiscard]] std::array<int, 4> buckets(dvec2 lo, dvec2 hi) const {
    const dvec2 a = glm::floor((lo - origin_) / size_), b = glm::floor((hi - origin_) / size_);
    if (!(a.x < nx_ && a.y < ny_ && b.x >= 0.0 && b.y >= 0.0)) return {0, 0, -1, -1};
    return {static_cast<int>(std::max(a.x, 0.0)), static_cast<int>(std::max(a.y, 0.0)),
            static_cast<int>(std::min(b.x, nx_ - 1.0)), static_cast<int>(std::min(b.y, ny_ - 1.0))};
  }

  double pad_ = 0.0, size_ = 0.0;
  dvec2 origin_{0.0}, grid_lo_{0.0}, grid_hi_{0.0};
  int nx_ = 0, ny_ = 0;
  bool used_ = false;
  std::vector<std::uint32_t> start_, places_, everywhere_, outside_, stamp_;
  std::uint32_t mark_ = 0;
};

}  // namespace aeoss
