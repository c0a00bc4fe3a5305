#pragma once
/// Element coverage for Frame 3, private to src/scan/ (coverage.cpp; scan.hpp is the
/// interface): polygons prepared for scanning, their 8 × 8 sub-element sample masks
/// and their exact area inside elements, shared by the Video Assembler (assemble.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "scan/scan.hpp"

namespace aeoss::scan_detail {

constexpr int samples_per_side = 8;  // 8 × 8 sub-element samples: one bit each of a uint64
constexpr std::uint64_t all_samples = ~std::uint64_t{0};

/// How many samples a mask holds: std::popcount inlined (the baseline x86-64 target has
/// no popcnt instruction, and the library call it falls back to showed in the profiles).
inline int count_samples(std::uint64_t m) {
  m = m - ((m >> 1) & 0x5555555555555555u);
  m = (m & 0x3333333333333333u) + ((m >> 2) & 0x3333333333333333u);
  m = (m + (m >> 4)) & 0x0F0F0F0F0F0F0F0Fu;
  return static_cast<int>((m * 0x0101010101010101u) >> 56);
}

/// An edge with its endpoints in canonical order (by y, then x), so that the two
/// polygons sharing it compute bit-identical crossings.
struct Edge {
  double x0, y0, x1, y1;
  float t0, t1;
  double inside_sign;  ///< +1 or −1: sign of the edge function inside the polygon
  bool tie_inside;     ///< a sample exactly on the edge belongs to this polygon
};

/// A polygon ready for scanning.
struct Prepared {
  std::span<const Edge> edges;
  double ymin = 0.0, ymax = 0.0;
  double xmin = 0.0, xmax = 0.0;
  float tmin = 0.0f, tmax = 0.0f;
};

/// Exact area of a convex polygon inside an element by Sutherland–Hodgman clipping to
/// its square, then the shoelace formula (`element_coverage`): first to the element's
/// line (y <= py <= y + 1), then to its column. A convex n-gon clipped by four lines has
/// at most n + 4 corners; each pass's input is closed by a copy of its first corner (one
/// slot more), so no index wraps. (The scan finds areas from `BandEdges` instead, and
/// takes nothing of a polygon of more corners than this allows either.)
constexpr std::size_t clip_capacity = 64;
struct ClipBuffer {
  dvec2 band[clip_capacity + 1];        ///< the polygon clipped to the line
  double band_x0 = 0.0, band_x1 = 0.0;  ///< its extent
  dvec2 work[2][clip_capacity + 1];
};

/// Prepares a polygon, appending its edges (at most one per corner) to `store`, which
/// must have room for them without growing: `edges` points into it.
Prepared prepare(const ProjectedPolygon& poly, std::vector<Edge>& store);

/// The 8 × 8 samples of element (x, y) inside the polygon, bit j·8 + i for sample (i, j)
/// (coverage.cpp tells how), without instruction-set extensions and with AVX-512 (the
/// same bits); `sample_mask` takes the second where the machine has it (`has_avx512`).
std::uint64_t sample_mask_portable(const Prepared& p, int x, int y);
std::uint64_t sample_mask_avx512(const Prepared& p, int x, int y);
extern const bool has_avx512;
inline std::uint64_t sample_mask(const Prepared& p, int x, int y) {
  return has_avx512 ? sample_mask_avx512(p, x, y) : sample_mask_portable(p, x, y);
}

/// Whether the two polygons share an edge (the same endpoints) and lie on its two
/// sides: then no sample is in both masks (the edge's test is the same in both, its
/// sign and tie rule opposite).
bool opposite_sides(const Prepared& a, const Prepared& b);

/// The areas of a line's elements inside a polygon clipped to the line (the band
/// polygon), without clipping per element. The polygon's signed area is the sum over its
/// edges of ∫ y dx along each; restricted to a column x <= px <= x + 1 the sum gives the
/// area inside the column, since the cuts along the column's sides are vertical and add
/// nothing. So an element's area is the sum of its edges' trapezoids within the column.
class BandEdges {
 public:
  /// The band polygon of line y, from the polygon's edges: each clipped to the line
  /// (its ends where it crosses the line's top or bottom found as `cross_section` finds
  /// them), in the order of a traversal of positive area (along an edge's canonical
  /// direction where its inside is positive), and, where the polygon reaches below the
  /// line, the cut along the line's bottom from `right` to `left` (its extent there),
  /// where that traversal runs from the right side to the left. The cut along the
  /// line's top, at height 0, adds nothing, and neither do vertical edges.
  void build(const Prepared& p, int y, bool below, double left, double right) {
    count_ = 0;
    if (p.edges.size() + 4 > clip_capacity) return;  // as clip_to_band: nothing of it
    const auto top = static_cast<double>(y), bottom = top + 1.0;
    for (const Edge& e : p.edges) {
      const double ya = std::max(e.y0, top), yb = std::min(e.y1, bottom);
      if (e.y0 == e.y1 ? !(e.y0 > top && e.y0 <= bottom) : !(ya < yb)) continue;
      const double xa = ya == e.y0 ? e.x0 : e.x0 + (e.x1 - e.x0) * ((ya - e.y0) / (e.y1 - e.y0));
      const double xb = yb == e.y1 ? e.x1 : e.x0 + (e.x1 - e.x0) * ((yb - e.y0) / (e.y1 - e.y0));
      if (e.inside_sign > 0.0)
        add(xa, ya - top, xb, yb - top);
      else
        add(xb, yb - top, xa, ya - top);
    }
    if (below) add(right, 1.0, left, 1.0);
  }

  /// The polygon's area inside element x of the line (at most 1).
  [[nodiscard]] double area(int x) const {
    const auto c0 = static_cast<double>(x), c1 = static_cast<double>(x + 1);
    double sum = 0.0;
    for (std::size_t k = 0; k < count_; ++k) {
      const Piece& e = pieces_[k];
      if (e.x1 <= c0 || e.x0 >= c1) continue;
      const bool cut0 = e.x0<c0, cut1 = e.x1> c1;
      const double t0 = cut0 ? c0 : e.x0, t1 = cut1 ? c1 : e.x1;
      const double h0 = cut0 ? e.y0 + e.slope * (c0 - e.x0) : e.y0;
      const double h1 = cut1 ? e.y0 + e.slope * (c1 - e.x0) : e.y1;
      sum += e.sign * (t1 - t0) * (h0 + h1);
    }
    return std::min(1.0, std::abs(sum) / 2.0);
  }

 private:
  /// The piece of the traversal from (ax, ay) to (bx, by) (heights from the line's top).
  void add(double ax, double ay, double bx, double by) {
    if (ax == bx) return;  // vertical: no area
    Piece& e = pieces_[count_++];
    const bool rightward = ax < bx;
    e.x0 = rightward ? ax : bx, e.x1 = rightward ? bx : ax;
    e.y0 = rightward ? ay : by, e.y1 = rightward ? by : ay;
    e.slope = (e.y1 - e.y0) / (e.x1 - e.x0);
    e.sign = rightward ? -1.0 : 1.0;
  }

  struct Piece {
    double x0, x1;  ///< its extent, x0 < x1
    double y0, y1;  ///< its heights there, from the line's top
    double slope;
    double sign;  ///< −1 running rightward, +1 leftward
  };
  Piece pieces_[clip_capacity];
  std::size_t count_ = 0;
};

}  // namespace aeoss::scan_detail
