// Element coverage (coverage.hpp): sample masks and exact area.
#include "scan/coverage.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <tuple>

namespace aeoss {

namespace scan_detail {

/// Prepares a polygon, appending its edges (at most one per corner) to `store`, which
/// must have room for them without growing: `edges` points into it.
Prepared prepare(const ProjectedPolygon& poly, std::vector<Edge>& store) {
  assert(store.capacity() - store.size() >= poly.corners.size());
  const std::size_t first = store.size();
  Prepared p;
  const auto& c = poly.corners;
  const std::size_t n = c.size();
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 < n ? i + 1 : 0;
    area += c[i].x * c[j].y - c[j].x * c[i].y;
  }
  const double orientation = area >= 0.0 ? 1.0 : -1.0;
  // Flat faces carry their face tone at every corner: gradient 0.
  auto tone = [&](const ScreenVertex& v) { return poly.smooth ? v.tone : poly.tone; };
  p.ymin = p.ymax = c[0].y;
  p.xmin = p.xmax = c[0].x;
  p.tmin = p.tmax = tone(c[0]);
  for (std::size_t i = 0; i < n; ++i) {
    const ScreenVertex& a = c[i];
    const ScreenVertex& b = c[i + 1 < n ? i + 1 : 0];
    p.ymin = std::min(p.ymin, a.y), p.ymax = std::max(p.ymax, a.y);
    p.xmin = std::min(p.xmin, a.x), p.xmax = std::max(p.xmax, a.x);
    p.tmin = std::min(p.tmin, tone(a)), p.tmax = std::max(p.tmax, tone(a));
    if (a.x == b.x && a.y == b.y) continue;
    const bool forward = std::tie(a.y, a.x) <= std::tie(b.y, b.x);
    const ScreenVertex& s = forward ? a : b;
    const ScreenVertex& e = forward ? b : a;
    // Traversal direction normalized to positive area; inside is to its left.
    const double dx = (b.x - a.x) * orientation, dy = (b.y - a.y) * orientation;
    store.push_back({s.x, s.y, e.x, e.y, tone(s), tone(e), forward ? orientation : -orientation,
                     dy > 0.0 || (dy == 0.0 && dx > 0.0)});
  }
  p.edges = std::span<const Edge>(store.data() + first, store.size() - first);
  return p;
}

/// The 8 × 8 samples of element (x, y) inside the polygon, bit j·8 + i for sample
/// (i, j). An edge's function at a sample is a column term plus a row term, f = c_i + r_j,
/// and the sample is inside when c_i > −r_j (c_i ≥ −r_j where ties are inside; the
/// other way round for an edge whose inside is negative). That is the sign of the
/// rounded sum c_i + r_j too, since a rounded sum keeps the exact sum's sign and is 0
/// only when it is. Both polygons sharing an edge compute the same terms (its endpoints
/// are in canonical order) and opposite tests, so their masks are exact complements.
constexpr double sample_step = 1.0 / samples_per_side;

inline double column_term(const Edge& e, int x, int i) {
  return -(e.y1 - e.y0) * ((x + (i + 0.5) * sample_step) - e.x0);
}
inline double negated_row_term(const Edge& e, int y, int j) {
  return -((e.x1 - e.x0) * ((y + (j + 0.5) * sample_step) - e.y0));
}

std::uint64_t sample_mask_portable(const Prepared& p, int x, int y) {
  std::uint64_t mask = all_samples;
  for (const Edge& e : p.edges) {
    std::uint64_t inside = 0;
    for (int j = 0; j < samples_per_side; ++j) {
      const double r = negated_row_term(e, y, j);
      for (int i = 0; i < samples_per_side; ++i) {
        const double c = column_term(e, x, i);
        const bool in =
            e.inside_sign > 0.0 ? (e.tie_inside ? c >= r : c > r) : (e.tie_inside ? c <= r : c < r);
        if (in) inside |= std::uint64_t{1} << (j * samples_per_side + i);
      }
    }
    mask &= inside;
    if (mask == 0) break;
  }
  return mask;
}

/// One edge's 64 samples with AVX-512: the eight column terms in one register, compared
/// with each row's term; the eight row masks joined in mask registers.
template <int predicate>
__attribute__((target("avx512f,avx512bw"))) inline std::uint64_t edge_samples(__m512d columns,
                                                                              const double* rows) {
  const __mmask8 m0 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[0]), predicate);
  const __mmask8 m1 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[1]), predicate);
  const __mmask8 m2 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[2]), predicate);
  const __mmask8 m3 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[3]), predicate);
  const __mmask8 m4 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[4]), predicate);
  const __mmask8 m5 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[5]), predicate);
  const __mmask8 m6 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[6]), predicate);
  const __mmask8 m7 = _mm512_cmp_pd_mask(columns, _mm512_set1_pd(rows[7]), predicate);
  const __mmask16 lo = _mm512_kunpackb(m1, m0), mid = _mm512_kunpackb(m3, m2);
  const __mmask16 hi = _mm512_kunpackb(m5, m4), top = _mm512_kunpackb(m7, m6);
  const __mmask32 low = _mm512_kunpackw(mid, lo), high = _mm512_kunpackw(top, hi);
  return _cvtmask64_u64(_mm512_kunpackd(high, low));
}

/// The same with AVX-512 (the same values, bit for bit; the module is built with
/// -ffp-contract=off).
__attribute__((target("avx512f,avx512bw"))) std::uint64_t sample_mask_avx512(const Prepared& p,
                                                                             int x, int y) {
  static_assert(samples_per_side == 8, "one register holds a row of samples");
  // Lane i: (i + 0.5) · step, exact.
  const __m512d offsets =
      _mm512_set_pd(7.5 * sample_step, 6.5 * sample_step, 5.5 * sample_step, 4.5 * sample_step,
                    3.5 * sample_step, 2.5 * sample_step, 1.5 * sample_step, 0.5 * sample_step);
  const __m512d sx = _mm512_add_pd(_mm512_set1_pd(x), offsets);
  const __m512d sy = _mm512_add_pd(_mm512_set1_pd(y), offsets);
  alignas(64) double rows[samples_per_side];
  std::uint64_t mask = all_samples;
  for (const Edge& e : p.edges) {
    const __m512d columns =
        _mm512_mul_pd(_mm512_set1_pd(-(e.y1 - e.y0)), _mm512_sub_pd(sx, _mm512_set1_pd(e.x0)));
    // −(b · (sy − y0)), lane j
    const __m512d r =
        _mm512_mul_pd(_mm512_set1_pd(e.x1 - e.x0), _mm512_sub_pd(sy, _mm512_set1_pd(e.y0)));
    _mm512_store_pd(rows, _mm512_sub_pd(_mm512_setzero_pd(), r));
    std::uint64_t inside;
    if (e.inside_sign > 0.0)
      inside = e.tie_inside ? edge_samples<_CMP_GE_OQ>(columns, rows)
                            : edge_samples<_CMP_GT_OQ>(columns, rows);
    else
      inside = e.tie_inside ? edge_samples<_CMP_LE_OQ>(columns, rows)
                            : edge_samples<_CMP_LT_OQ>(columns, rows);
    mask &= inside;
    if (mask == 0) break;
  }
  return mask;
}

// (Set before main: the features are read after __builtin_cpu_init, which a static
// initializer must call itself.)
const bool has_avx512 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
}();

/// One pass: keeps the side of the line `axis` = limit at or above it (keep_above) or
/// at or below it. `in` holds n corners and one free slot.
std::size_t clip_pass(dvec2* in, std::size_t n, int axis, bool keep_above, double limit,
                      dvec2* out) {
  in[n] = in[0];
  std::size_t m = 0;
  bool ia = keep_above ? in[0][axis] >= limit : in[0][axis] <= limit;
  for (std::size_t i = 0; i < n; ++i) {
    const dvec2& a = in[i];
    const dvec2& b = in[i + 1];
    const bool ib = keep_above ? b[axis] >= limit : b[axis] <= limit;
    if (ia) out[m++] = a;
    if (ia != ib) out[m++] = a + (b - a) * ((limit - a[axis]) / (b[axis] - a[axis]));
    ia = ib;
  }
  return m;
}

/// The polygon clipped to y <= py <= y + 1 into `buffer.band`; its corner count (below
/// 3: nothing of it on the line).
std::size_t clip_to_band(std::span<const ScreenVertex> corners, int y, ClipBuffer& buffer) {
  std::size_t n = corners.size();
  if (n + 4 > clip_capacity) return 0;
  dvec2* in = buffer.work[0];
  for (std::size_t i = 0; i < n; ++i) in[i] = {corners[i].x, corners[i].y};
  if (n >= 3) n = clip_pass(in, n, 1, true, static_cast<double>(y), buffer.work[1]);
  if (n >= 3) n = clip_pass(buffer.work[1], n, 1, false, static_cast<double>(y + 1), buffer.band);
  if (n < 3) return 0;
  buffer.band_x0 = buffer.band_x1 = buffer.band[0].x;
  for (std::size_t i = 1; i < n; ++i)
    buffer.band_x0 = std::min(buffer.band_x0, buffer.band[i].x),
    buffer.band_x1 = std::max(buffer.band_x1, buffer.band[i].x);
  return n;
}

/// Area of the band polygon (n corners) inside element x of its line.
double band_coverage(ClipBuffer& buffer, std::size_t n, int x) {
  // A pass whose line has every corner on its kept side returns the corners as they
  // are, so it is skipped.
  dvec2* poly = buffer.band;
  if (n >= 3 && buffer.band_x0 < x)
    n = clip_pass(poly, n, 0, true, static_cast<double>(x), buffer.work[0]), poly = buffer.work[0];
  if (n >= 3 && buffer.band_x1 > x + 1) {
    dvec2* out = poly == buffer.work[0] ? buffer.work[1] : buffer.work[0];
    n = clip_pass(poly, n, 0, false, static_cast<double>(x + 1), out), poly = out;
  }
  if (n < 3) return 0.0;
  poly[n] = poly[0];
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) area += poly[i].x * poly[i + 1].y - poly[i + 1].x * poly[i].y;
  return std::min(1.0, std::abs(area) / 2.0);
}

/// Whether the two polygons share an edge (the same endpoints) and lie on its two
/// sides: then no sample is in both masks (the edge's test is the same in both, its
/// sign and tie rule opposite).
bool opposite_sides(const Prepared& a, const Prepared& b) {
  for (const Edge& e : a.edges)
    for (const Edge& f : b.edges)
      if (e.x0 == f.x0 && e.y0 == f.y0 && e.x1 == f.x1 && e.y1 == f.y1 &&
          e.inside_sign != f.inside_sign && e.tie_inside != f.tie_inside)
        return true;
  return false;
}

}  // namespace scan_detail

using namespace scan_detail;

std::uint64_t element_samples(const std::vector<ScreenVertex>& corners, int x, int y,
                              bool portable) {
  ProjectedPolygon poly;
  poly.corners = corners;
  std::vector<Edge> edges;
  edges.reserve(corners.size());
  const Prepared p = prepare(poly, edges);
  return portable ? sample_mask_portable(p, x, y) : sample_mask(p, x, y);
}

double element_coverage(const std::vector<ScreenVertex>& corners, int x, int y) {
  ClipBuffer band;
  return band_coverage(band, clip_to_band(corners, y, band), x);
}

}  // namespace aeoss
