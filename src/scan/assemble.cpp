// The Video Assembler (scan.hpp): the line scanner and a frame's priority units, front
// to back, into spans; element coverage comes from coverage.hpp.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "scan/coverage.hpp"
#include "scan/scan.hpp"

namespace aeoss {

using namespace scan_detail;

namespace {

/// The polygon's left and right boundary at height `yy`, with their tones. `closed`:
/// count edges that end at yy (for extents); otherwise half-open [y0, y1) (fill rule).
bool cross_section(const Prepared& p, double yy, bool closed, double& xl, float& tl, double& xr,
                   float& tr) {
  xl = std::numeric_limits<double>::infinity();
  xr = -xl;
  for (const Edge& e : p.edges) {
    if (e.y0 == e.y1) continue;
    if (yy < e.y0 || yy > e.y1 || (!closed && yy == e.y1)) continue;
    const double f = (yy - e.y0) / (e.y1 - e.y0);
    const double x = e.x0 + (e.x1 - e.x0) * f;
    const float t = static_cast<float>(e.t0 + (e.t1 - e.t0) * f);
    if (x < xl) xl = x, tl = t;
    if (x > xr) xr = x, tr = t;
  }
  return xl <= xr;
}

/// One polygon on one scan line.
struct Row {
  std::uint32_t polygon = 0;
  int first = 0, last = 0;            ///< elements covered (point) or touched (AA), [first, last)
  int full_first = 0, full_last = 0;  ///< AA: elements wholly inside
  double tone_x = 0.0;                ///< tone(x) = tone + gradient · (x + 0.5 − tone_x)
  float tone = 0.0f, gradient = 0.0f;

  [[nodiscard]] float tone_at(int x) const {
    return tone + gradient * static_cast<float>(x + 0.5 - tone_x);
  }
};

bool point_row(const Prepared& p, std::uint32_t polygon, int y, int width, Row& row) {
  double xl, xr;
  float tl = 0, tr = 0;
  if (!cross_section(p, y + 0.5, false, xl, tl, xr, tr)) return false;
  row.polygon = polygon;
  row.first = static_cast<int>(std::clamp(std::ceil(xl - 0.5), 0.0, static_cast<double>(width)));
  row.last = static_cast<int>(std::clamp(std::ceil(xr - 0.5), 0.0, static_cast<double>(width)));
  row.tone_x = xl;
  row.tone = tl;
  row.gradient = xr > xl ? static_cast<float>((tr - tl) / (xr - xl)) : 0.0f;
  return row.first < row.last;
}

/// A polygon's extent at the bottom of the last line it was scanned on: the top of the next.
struct Section {
  double yy = std::numeric_limits<double>::quiet_NaN();
  double left = 0.0, right = 0.0;
  bool found = false;
};

bool band_row(const Prepared& p, std::uint32_t polygon, int y, int width, Row& row,
              std::span<const ScreenVertex> corners, Section& last) {
  const double ya = std::max<double>(y, p.ymin), yb = std::min<double>(y + 1, p.ymax);
  if (!(ya < yb)) return false;
  double la, ra, lb, rb;
  float ta = 0, tb = 0, tc = 0, td = 0;
  const bool found_a = ya == last.yy ? (la = last.left, ra = last.right, last.found)
                                     : cross_section(p, ya, true, la, ta, ra, tb);
  const bool found_b = cross_section(p, yb, true, lb, tc, rb, td);
  last = {yb, lb, rb, found_b};
  if (!found_a || !found_b) return false;
  double lo = std::min(la, lb), hi = std::max(ra, rb);
  for (const ScreenVertex& c : corners)
    if (c.y > ya && c.y < yb) lo = std::min(lo, c.x), hi = std::max(hi, c.x);
  row.polygon = polygon;
  row.first = static_cast<int>(std::clamp(std::floor(lo), 0.0, static_cast<double>(width)));
  row.last = static_cast<int>(std::clamp(std::ceil(hi), 0.0, static_cast<double>(width)));
  row.full_first = row.full_last = row.first;
  if (ya == y && yb == y + 1) {
    const double inner_l = std::max(la, lb), inner_r = std::min(ra, rb);
    const int f0 =
        static_cast<int>(std::clamp(std::ceil(inner_l), 0.0, static_cast<double>(width)));
    const int f1 =
        static_cast<int>(std::clamp(std::floor(inner_r), 0.0, static_cast<double>(width)));
    if (f0 < f1) row.full_first = f0, row.full_last = f1;
  }
  // Tones from the cross-section through the element centres (or the band's middle);
  // a polygon of one tone has it everywhere.
  if (p.tmin == p.tmax) {
    row.tone_x = 0.0;
    row.tone = p.tmin;
    row.gradient = 0.0f;
    return row.first < row.last;
  }
  double xl, xr;
  float tl = 0, tr = 0;
  const double ym = (y + 0.5 >= p.ymin && y + 0.5 <= p.ymax) ? y + 0.5 : (ya + yb) / 2;
  if (cross_section(p, ym, true, xl, tl, xr, tr)) {
    row.tone_x = xl;
    row.tone = tl;
    row.gradient = xr > xl ? static_cast<float>((tr - tl) / (xr - xl)) : 0.0f;
  }
  return row.first < row.last;
}

/// Which elements of a scan line are covered, one bit each, so that front-to-back
/// writing finds a row's uncovered runs a word at a time and touches each element once:
/// a view of the line's words in its frame's `CoverageLines`.
class CoverageLine {
 public:
  /// `words`: width / 64 + 1 of them; the last word's bits past the width stay free.
  CoverageLine(std::uint64_t* words, int width) : width_(width), words_(words) {}
  /// The first uncovered element at or after x (the width when there is none).
  [[nodiscard]] int next_free(int x) const {
    if (x >= width_) return width_;
    auto k = static_cast<std::size_t>(x) / 64;
    std::uint64_t free = ~words_[k] & (all_bits << (x % 64));
    while (free == 0) free = ~words_[++k];  // the last word's bits past the width stay free
    return std::min(width_, static_cast<int>(k * 64) + std::countr_zero(free));
  }
  /// The first covered element in [x, limit), or limit.
  [[nodiscard]] int next_covered(int x, int limit) const {
    if (x >= limit) return limit;
    auto k = static_cast<std::size_t>(x) / 64;
    std::uint64_t covered = words_[k] & (all_bits << (x % 64));
    while (covered == 0) {
      if (static_cast<int>((k + 1) * 64) >= limit) return limit;
      covered = words_[++k];
    }
    return std::min(limit, static_cast<int>(k * 64) + std::countr_zero(covered));
  }
  [[nodiscard]] bool covered(int x) const {
    return (words_[static_cast<std::size_t>(x) / 64] >> (x % 64)) & 1u;
  }
  void cover(int x) { words_[static_cast<std::size_t>(x) / 64] |= std::uint64_t{1} << (x % 64); }
  /// Calls f(x), in ascending order, for each element covered here and not in `other`
  /// (of the same width).
  template <class F>
  void each_covered_not(const CoverageLine& other, F&& f) const {
    const std::size_t words = static_cast<std::size_t>(width_) / 64 + 1;
    for (std::size_t k = 0; k < words; ++k)
      for (std::uint64_t bits = words_[k] & ~other.words_[k]; bits != 0; bits &= bits - 1) {
        const int x = static_cast<int>(k * 64) + std::countr_zero(bits);
        if (x < width_) f(x);
      }
  }
  /// Marks [first, last) covered.
  void cover(int first, int last) {
    for (int x = first; x < last;) {
      const auto k = static_cast<std::size_t>(x) / 64;
      const int end = std::min(last, static_cast<int>(k * 64) + 64);
      const int bits = end - x;
      words_[k] |= (bits == 64 ? all_bits : ((std::uint64_t{1} << bits) - 1)) << (x % 64);
      x = end;
    }
  }

 private:
  static constexpr std::uint64_t all_bits = ~std::uint64_t{0};
  int width_;
  std::uint64_t* words_;
};

/// A frame's lines of coverage bits in one array (all uncovered at first).
class CoverageLines {
 public:
  CoverageLines(int lines, int width)
      : width_(width),
        per_line_(static_cast<std::size_t>(width) / 64 + 1),
        words_(static_cast<std::size_t>(lines) * per_line_, 0) {}
  CoverageLine operator[](std::size_t y) { return {words_.data() + y * per_line_, width_}; }
  /// (A view of a const frame's line: only its const members are for use.)
  const CoverageLine operator[](std::size_t y) const {
    return {const_cast<std::uint64_t*>(words_.data()) + y * per_line_, width_};
  }

 private:
  int width_;
  std::size_t per_line_;
  std::vector<std::uint64_t> words_;
};

/// Depth along the boresight where the ray through screen point (px, py) meets the
/// polygon's plane.
double depth_at_point(const ProjectedPolygon& poly, const Camera& camera, double px, double py) {
  const double sx = (px * 2.0 / camera.width - 1.0) * camera.tan_half_h;
  const double sy = (1.0 - py * 2.0 / camera.height) * camera.tan_half_v;
  const double denom = poly.normal.x + poly.normal.y * sx + poly.normal.z * sy;
  const double u = denom != 0.0 ? poly.offset / denom : camera.near;
  return u >= camera.near ? u : camera.near;
}

/// Depth along the boresight where element (x, y)'s centre ray meets the polygon's plane.
double depth_at(const ProjectedPolygon& poly, const Camera& camera, int x, int y) {
  return depth_at_point(poly, camera, x + 0.5, y + 0.5);
}

/// The mean position, in the element's own coordinates ([0, 1]²), of the samples of a
/// non-empty mask (bit j·8 + i for sample (i, j)). Inside the convex hull of those
/// samples, so inside every convex polygon that holds them all.
dvec2 mask_centre(std::uint64_t mask) {
  int count = 0, si = 0, sj = 0;
  for (; mask != 0; mask &= mask - 1, ++count) {
    const int bit = std::countr_zero(mask);
    si += bit % samples_per_side, sj += bit / samples_per_side;
  }
  return {(si / static_cast<double>(count) + 0.5) / samples_per_side,
          (sj / static_cast<double>(count) + 0.5) / samples_per_side};
}

/// The columns and rows [i0, i1] × [j0, j1] of the box around a non-empty mask's samples.
void mask_box(std::uint64_t mask, int& i0, int& i1, int& j0, int& j1) {
  j0 = std::countr_zero(mask) / samples_per_side;
  j1 = (63 - std::countl_zero(mask)) / samples_per_side;
  std::uint64_t columns = mask | mask >> 32;
  columns |= columns >> 16;
  columns |= columns >> 8;
  const auto row = static_cast<std::uint8_t>(columns & 0xFFu);
  i0 = std::countr_zero(row);
  i1 = 7 - std::countl_zero(row);
}

/// Whether polygon a, at depth ua, is in front of b at ub: nearer, or within a small
/// tolerance and of a nearer layer (a decal on its terrain).
bool in_front(const ProjectedPolygon& a, double ua, const ProjectedPolygon& b, double ub) {
  const double tolerance = 1e-5 * std::max(ua, ub);
  if (std::abs(ua - ub) <= tolerance && a.layer != b.layer) return a.layer < b.layer;
  return ua < ub;
}

constexpr std::uint32_t none = 0xFFFFFFFFu;  ///< no polygon

/// What the anti-aliased scan keeps per element, side by side: an element's fragments
/// read and write all of it at once.
struct ElementState {
  std::uint64_t mask;  ///< the samples nearer polygons hold
  float weight;        ///< the shares given so far
  /// The element's first partial polygon, mask not yet drawn (`none`: no such), and its
  /// second, across an edge from the first, mask not yet drawn.
  std::uint32_t pending, pending2;
};

/// Per-element arrays of a frame scan, kept for the next frame of the same thread.
struct ScanBuffers {
  std::vector<ElementState> state;
  std::vector<std::vector<Span>> lines;
};

ScanBuffers& kept_buffers() {
  thread_local ScanBuffers buffers;
  return buffers;
}

/// Frame 3 over a whole frame, one priority unit at a time (each unit's lines in turn),
/// so that what is closed can be asked between units. Every element's state (weight,
/// mask, pending polygons; which elements are touched, whole, covered) is kept for the
/// frame; the result is the same as scanning line after line, since each element sees
/// the same units in the same order.
class FrameScanner final : public CoverageQuery {
 public:
  FrameScanner(const View& view, const Camera& camera, bool antialias)
      : view_(view),
        camera_(camera),
        antialias_(antialias),
        coverage_(camera.height, antialias ? 0 : camera.width),
        touched_(camera.height, antialias ? camera.width : 0),
        whole_(touched_),
        deferred_(touched_),
        full_(touched_),
        ends_(static_cast<std::size_t>(camera.width) + 1, 0) {
    // The per-element arrays are kept from frame to frame (per thread): an element's
    // state is set when it is first touched, so they need no clearing.
    ScanBuffers& kept = kept_buffers();
    state_.swap(kept.state), lines_.swap(kept.lines);
    state_.resize(antialias ? elements() : 0, ElementState{0, 0.0f, none, none});
    lines_.resize(static_cast<std::size_t>(camera.height));
    for (std::vector<Span>& line : lines_) line.clear();
  }
  ~FrameScanner() override {
    ScanBuffers& kept = kept_buffers();
    state_.swap(kept.state), lines_.swap(kept.lines);
  }
  FrameScanner(const FrameScanner&) = delete;
  FrameScanner& operator=(const FrameScanner&) = delete;

  /// Prepares the view's polygons not yet seen and scans units [first_unit, end).
  void scan_units(std::size_t first_unit) {
    for (std::size_t p = prepared_.size(); p < view_.polygons.size(); ++p) add_polygon(p);
    for (std::size_t u = first_unit; u < view_.units.size(); ++u) scan_unit(view_.units[u]);
  }

  /// Elements whose centre a polygon holds (point sampled), or that no later polygon
  /// can add to (anti-aliased: wholly covered, or with shares summing to 1).
  [[nodiscard]] bool closed(int x0, int y0, int x1, int y1) const override {
    const CoverageLines& lines = antialias_ ? full_ : coverage_;
    for (int y = y0; y < y1; ++y)
      if (lines[static_cast<std::size_t>(y)].next_free(x0) < x1) return false;
    return true;
  }

  /// Closes the seams and puts each line's spans in element order: sorted into a
  /// buffer of one line, which stays in the cache, then appended to the frame's array,
  /// reserved, not filled first (a frame's spans are megabytes: one pass of writing
  /// them fewer).
  VideoAssembler finish() {
    VideoAssembler vas;
    vas.width = camera_.width;
    vas.height = camera_.height;
    vas.line_start.assign(static_cast<std::size_t>(camera_.height) + 1, 0);
    for (std::size_t y = 0; y < lines_.size(); ++y)
      vas.line_start[y + 1] = vas.line_start[y] + lines_[y].size();
    vas.spans.reserve(vas.line_start.back());
    for (int y = 0; y < camera_.height; ++y) {
      std::vector<Span>& out = lines_[static_cast<std::size_t>(y)];
      if (line_sorted_.size() < out.size()) line_sorted_.resize(out.size());
      const std::span<Span> sorted(line_sorted_.data(), out.size());
      // Ascending elements, in the order written where they tie (an element's fragments,
      // front to back). A line of few spans is sorted by insertion; a fuller one by
      // counting, where `ends_` (zero outside a line's use) counts the spans starting at
      // each element, its running sum then gives where each element's spans start, and
      // they are placed there.
      if (out.size() <= few_spans) {
        // Keys of element and place written, each unique: sorted as integers, then the
        // spans gathered in their order.
        keys_.clear();
        for (std::size_t k = 0; k < out.size(); ++k)
          keys_.push_back(static_cast<std::uint64_t>(out[k].first) << 32 | k);
        for (std::size_t i = 1; i < keys_.size(); ++i) {
          const std::uint64_t key = keys_[i];
          std::size_t j = i;
          for (; j > 0 && keys_[j - 1] > key; --j) keys_[j] = keys_[j - 1];
          keys_[j] = key;
        }
        for (std::size_t k = 0; k < keys_.size(); ++k) sorted[k] = out[keys_[k] & 0xFFFFFFFFu];
      } else {
        int lo = camera_.width, hi = 0;
        for (const Span& span : out) {
          ++ends_[static_cast<std::size_t>(span.first) + 1];
          lo = std::min(lo, span.first), hi = std::max(hi, span.first);
        }
        std::uint32_t sum = 0;  // (kept in a register: a sum through memory waits on each store)
        for (auto e = static_cast<std::size_t>(lo) + 1; e <= static_cast<std::size_t>(hi) + 1; ++e)
          sum += ends_[e], ends_[e] = sum;
        for (const Span& span : out) sorted[ends_[static_cast<std::size_t>(span.first)]++] = span;
        std::fill(ends_.begin() + lo, ends_.begin() + hi + 2, 0u);
      }
      if (antialias_) close_seams(y, sorted);
      vas.spans.insert(vas.spans.end(), sorted.begin(), sorted.end());
      out.clear();
    }
    return vas;
  }

 private:
  [[nodiscard]] std::size_t elements() const {
    return static_cast<std::size_t>(camera_.width) * static_cast<std::size_t>(camera_.height);
  }
  [[nodiscard]] std::size_t at(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(camera_.width) +
           static_cast<std::size_t>(x);
  }

  /// Prepares polygon p. Its edges go to one store; when the store must grow, every
  /// prepared polygon's edges are pointed at the new store.
  void add_polygon(std::size_t p) {
    const ProjectedPolygon& poly = view_.polygons[p];
    if (edges_.capacity() - edges_.size() < poly.corners.size()) {
      std::vector<Edge> grown;
      grown.reserve(std::max(2 * edges_.capacity(), edges_.size() + poly.corners.size() + 256));
      grown.insert(grown.end(), edges_.begin(), edges_.end());
      for (std::size_t q = 0; q < prepared_.size(); ++q)
        prepared_[q].edges =
            std::span<const Edge>(grown.data() + edge_first_[q], prepared_[q].edges.size());
      edges_.swap(grown);
    }
    edge_first_.push_back(edges_.size());
    prepared_.push_back(prepare(poly, edges_));
    if (antialias_) {
      // The inverse of its plane's depth, linear on the screen: (nx + ny·sx + nz·sy) / offset.
      const double scale = 1.0 / poly.offset;
      inverse_.emplace_back((poly.normal.x - poly.normal.y * camera_.tan_half_h +
                             poly.normal.z * camera_.tan_half_v) *
                                scale,
                            2.0 * poly.normal.y * camera_.tan_half_h / camera_.width * scale,
                            -2.0 * poly.normal.z * camera_.tan_half_v / camera_.height * scale);
    }
    const Prepared& pp = prepared_.back();
    const int y0 = antialias_ ? static_cast<int>(std::floor(pp.ymin))
                              : static_cast<int>(std::ceil(pp.ymin - 0.5));
    const int y1 = antialias_ ? static_cast<int>(std::ceil(pp.ymax))
                              : static_cast<int>(std::ceil(pp.ymax - 0.5));
    line_range_.emplace_back(std::max(0, y0), std::min(camera_.height, y1));
    const auto w = static_cast<double>(camera_.width);
    column_range_.emplace_back(static_cast<int>(std::clamp(std::floor(pp.xmin), 0.0, w)),
                               static_cast<int>(std::clamp(std::ceil(pp.xmax), 0.0, w)));
    sections_.emplace_back();
  }

  /// Scans one unit: its polygons bucketed by the lines they touch, in priority order.
  void scan_unit(const PriorityUnit& unit) {
    // A polygon whose box on screen is closed (no later polygon adds to any element of
    // it) would add nothing: it is passed over, its lines left unscanned.
    open_.clear();
    for (std::uint32_t p = unit.first; p < unit.first + unit.count; ++p)
      if (!closed(column_range_[p].first, line_range_[p].first, column_range_[p].second,
                  line_range_[p].second))
        open_.push_back(p);
    int ylo = camera_.height, yhi = 0;
    for (const std::uint32_t p : open_)
      ylo = std::min(ylo, line_range_[p].first), yhi = std::max(yhi, line_range_[p].second);
    if (ylo >= yhi) return;
    bucket_start_.assign(static_cast<std::size_t>(yhi - ylo) + 1, 0);
    for (const std::uint32_t p : open_)
      for (int y = line_range_[p].first; y < line_range_[p].second; ++y)
        ++bucket_start_[static_cast<std::size_t>(y - ylo) + 1];
    for (std::size_t k = 1; k < bucket_start_.size(); ++k) bucket_start_[k] += bucket_start_[k - 1];
    buckets_.resize(bucket_start_.back());
    fill_.assign(bucket_start_.begin(), bucket_start_.end() - 1);
    for (const std::uint32_t p : open_)
      for (int y = line_range_[p].first; y < line_range_[p].second; ++y)
        buckets_[fill_[static_cast<std::size_t>(y - ylo)]++] = p;
    for (int y = ylo; y < yhi; ++y) {
      const auto b = static_cast<std::size_t>(y - ylo);
      rows_.clear();
      // Nor is a polygon on a line where its columns are all closed.
      const CoverageLine& closed_line =
          (antialias_ ? full_ : coverage_)[static_cast<std::size_t>(y)];
      for (std::size_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) {
        Row row;
        const std::uint32_t p = buckets_[k];
        if (closed_line.next_free(column_range_[p].first) >= column_range_[p].second) continue;
        const bool touched = antialias_ ? band_row(prepared_[p], p, y, camera_.width, row,
                                                   view_.polygons[p].corners, sections_[p])
                                        : point_row(prepared_[p], p, y, camera_.width, row);
        if (touched) rows_.push_back(row);
      }
      if (rows_.empty()) continue;
      // A unit resolved by depth is so on every line, whatever rows it has there: the
      // spans do not depend on which of its polygons were culled.
      std::vector<Span>& out = lines_[static_cast<std::size_t>(y)];
      if (antialias_)
        unit.by_depth ? aa_by_depth(y, out) : aa_in_order(y, out);
      else
        unit.by_depth ? point_by_depth(y, out) : point_in_order(y, out);
    }
  }

 private:
  /// Where the polygons' samples cover every sample of an element but their weights,
  /// estimated from the masks, sum to less than 1 (three or more polygons sharing it
  /// partly), scales the element's fragments to sum to 1: no background shows through.
  /// Such elements are touched and not full; their spans are found in `sorted`, the
  /// line's spans in element order, as the elements are visited in that order.
  void close_seams(int y, std::span<Span> sorted) {
    std::size_t s = 0;
    touched_[static_cast<std::size_t>(y)].each_covered_not(
        full_[static_cast<std::size_t>(y)], [&](int x) {
          const std::size_t k = at(x, y);
          if (state_[k].pending != none && deferred_[y].covered(x)) draw(state_[k].pending, x, y);
          if (state_[k].pending2 != none) draw(state_[k].pending2, x, y);
          while (s < sorted.size() && sorted[s].first < x) ++s;
          if (state_[k].mask != all_samples || !(state_[k].weight > 0.0f)) return;
          for (std::size_t t = s; t < sorted.size() && sorted[t].first == x; ++t)
            if (sorted[t].fragment) sorted[t].coverage /= state_[k].weight;
        });
  }

  void point_in_order(int y, std::vector<Span>& out) {
    for (const Row& row : rows_) {
      for (int x = coverage_[y].next_free(row.first); x < row.last;) {
        const int end = coverage_[y].next_covered(x, row.last);
        coverage_[y].cover(x, end);
        out.push_back({x, end - x, row.tone_at(x), row.gradient, row.polygon, 1.0f});
        x = coverage_[y].next_free(end);
      }
    }
  }

  void point_by_depth(int y, std::vector<Span>& out) {
    int lo = camera_.width, hi = 0;
    for (const Row& r : rows_) lo = std::min(lo, r.first), hi = std::max(hi, r.last);
    best_.assign(static_cast<std::size_t>(hi - lo), Best{});
    count_rows(lo, hi);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Row& row = rows_[r];
      const ProjectedPolygon& poly = view_.polygons[row.polygon];
      for (int x = coverage_[y].next_free(row.first); x < row.last;
           x = coverage_[y].next_free(x + 1)) {
        Best& b = best_[static_cast<std::size_t>(x - lo)];
        if (count_[static_cast<std::size_t>(x - lo)] == 1) {  // no other polygon of the unit here
          b = {static_cast<int>(r), 0.0};
          continue;
        }
        const double u = depth_at(poly, camera_, x, y);
        if (b.row < 0 ||
            in_front(poly, u, view_.polygons[rows_[static_cast<std::size_t>(b.row)].polygon], b.u))
          b = {static_cast<int>(r), u};
      }
    }
    int x = lo;
    while (x < hi) {
      const int r = best_[static_cast<std::size_t>(x - lo)].row;
      if (r < 0) {
        ++x;
        continue;
      }
      const int start = x;
      while (x < hi && best_[static_cast<std::size_t>(x - lo)].row == r) ++x;
      coverage_[y].cover(start, x);
      const Row& row = rows_[static_cast<std::size_t>(r)];
      out.push_back({start, x - start, row.tone_at(start), row.gradient, row.polygon, 1.0f});
    }
  }

  /// Per entry of an element two of whose polygons change places inside it.
  struct Shared {
    std::uint64_t samples = 0;  ///< the entry's polygon's samples of the element
    std::uint64_t hidden = 0;   ///< of those, the ones nearer polygons of the unit hold
    bool masked = false;        ///< samples set (resolve_samples)
  };
  /// Adds a polygon's share of element (x, y): `area` of it inside (1: wholly inside).
  /// Sample masks are needed only where two polygons share an element partly, so they
  /// are computed then: the first partial polygon of an element is kept pending.
  /// `shared`: its samples, some of which polygons of its own unit hold in front of it,
  /// where their depths cross inside the element (aa_by_depth); its share is then what
  /// its samples leave uncovered, and only the samples it shows join the element's mask.
  void add_fragment(const Row& row, int x, int y, double area, std::vector<Span>& out,
                    const Shared* shared = nullptr) {
    const std::size_t k = at(x, y);
    if (whole_[y].covered(x)) return;
    if (!touched_[y].covered(x))
      state_[k].weight = 0.0f, state_[k].mask = 0, state_[k].pending = none,
      state_[k].pending2 = none;
    else if (state_[k].weight >= 1.0f)
      return;
    // Within rounding of 1 is whole: a polygon clipped to the window's edge may end a
    // hair short of it (by 1e-13 of an element), and its last column is still its own.
    const bool whole = area >= 1.0 - 1e-9 && !shared;
    std::uint64_t samples = all_samples;
    float w;
    if (shared) [[unlikely]] {
      w = shared_share(*shared, x, y, k, area, samples);
    } else if (whole) {
      w = 1.0f - state_[k].weight;
    } else if (state_[k].weight == 0.0f) {
      w = static_cast<float>(area);  // nothing nearer here: the exact area
      state_[k].pending = row.polygon;
      samples = 0;
    } else {
      // A pending polygon on the other side of an edge this one shares holds none of
      // its samples: its mask can wait (close_seams draws it if it is still needed).
      if (state_[k].pending2 != none && !across_edge(state_[k].pending2, row.polygon))
        draw(state_[k].pending2, x, y);
      bool waits = false;
      if (state_[k].pending != none) {
        if (across_edge(state_[k].pending, row.polygon)) {
          deferred_[y].cover(x);
          waits = state_[k].mask == 0 && state_[k].pending2 == none;
        } else {
          draw(state_[k].pending, x, y);
        }
      }
      if (waits) {
        // The second polygon here, across an edge from the first: no drawn sample is
        // one of its own, so its share is its area, and its mask can wait as well.
        w = static_cast<float>(area);
        state_[k].pending2 = row.polygon;
        samples = 0;
      } else {
        samples = sample_mask(prepared_[row.polygon], x, y);
        w = unheld_share(area, samples, state_[k].mask);  // capped below by what is left
      }
      w = std::min(w, 1.0f - state_[k].weight);
    }
    // Only an element nothing covered before becomes part of a whole span; a share
    // added to earlier fragments stays a fragment, so that they are blended.
    const bool fresh = state_[k].weight == 0.0f;
    if (whole) state_[k].pending = none, state_[k].pending2 = none;
    state_[k].mask |= samples;
    if (whole)
      state_[k].weight = 1.0f, whole_[y].cover(x);
    else
      state_[k].weight += w;
    if (state_[k].weight >= 1.0f) full_[y].cover(x);
    if (state_[k].weight > 0.0f)
      touched_[y].cover(x);  // (a share rounding to 0 leaves it untouched)
    if (w <= 0.0f) return;
    const float tone =
        std::clamp(row.tone_at(x), prepared_[row.polygon].tmin, prepared_[row.polygon].tmax);
    const bool span = fresh && whole;
    // Whole, previously empty elements next to each other form one span.
    if (span && !out.empty()) {
      Span& last = out.back();
      if (!last.fragment && last.polygon == row.polygon && last.first + last.count == x) {
        ++last.count;
        return;
      }
    }
    out.push_back({x, 1, span ? row.tone_at(x) : tone, row.gradient, row.polygon, w, !span});
  }

  /// add_fragment's share of a polygon in element (x, y) (index k) when some of its
  /// samples are held in front of it by polygons of its unit (`shared.hidden`): its area
  /// times the part of its samples nothing holds, and in `samples` the ones it shows.
  [[gnu::noinline]] float shared_share(const Shared& shared, int x, int y, std::size_t k,
                                       double area, std::uint64_t& samples) {
    if (state_[k].pending != none) draw(state_[k].pending, x, y);
    if (state_[k].pending2 != none) draw(state_[k].pending2, x, y);
    samples = shared.samples & ~shared.hidden;
    return std::min(unheld_share(area, shared.samples, state_[k].mask | shared.hidden),
                    1.0f - state_[k].weight);
  }

  /// A polygon's exact area in an element, reduced by the share of its `samples` that
  /// `held` holds (nearer polygons); a sliver between samples keeps its area.
  static float unheld_share(double area, std::uint64_t samples, std::uint64_t held) {
    const int drawn = count_samples(samples);
    return drawn > 0
               ? static_cast<float>(area) * static_cast<float>(count_samples(samples & ~held)) /
                     static_cast<float>(drawn)
               : static_cast<float>(area);
  }

  /// Draws the mask of a polygon pending at element (x, y) into the element's mask; it
  /// is pending no longer.
  void draw(std::uint32_t& pending, int x, int y) {
    state_[at(x, y)].mask |= sample_mask(prepared_[pending], x, y);
    pending = none;
  }

  /// opposite_sides of two polygons, remembered: along a shared edge the same two meet
  /// in element after element.
  bool across_edge(std::uint32_t a, std::uint32_t b) {
    PairAnswer& slot = pairs_[(a * 2654435761u ^ b) % pairs_.size()];
    if (slot.a != a || slot.b != b) slot = {a, b, opposite_sides(prepared_[a], prepared_[b])};
    return slot.opposite;
  }

  /// Polygon p's band on line y, its extent at the line's bottom from its last band_row.
  void build_band(BandEdges& band, std::uint32_t p, int y) const {
    const Section& bottom = sections_[p];
    band.build(prepared_[p], y, prepared_[p].ymax > y + 1.0, bottom.left, bottom.right);
  }

  /// Row `row`'s shares of elements [a, b) of line y (within the row's extent): runs of
  /// elements wholly inside that nothing touched yet become one span each; elements
  /// partly inside take their area from the polygon clipped to the line (`band`, built
  /// on first use: `built`).
  void aa_row(const Row& row, int y, int a, int b, BandEdges& band, char& built,
              std::vector<Span>& out) {
    // Elements no later polygon adds to (`full_`) are passed over: add_fragment would
    // return at once, so their areas are not computed (in the city approach's middle
    // frame, 211 000 of the 304 000 edge elements asked for).
    const CoverageLine& closed = full_[static_cast<std::size_t>(y)];
    CoverageLine touched = touched_[static_cast<std::size_t>(y)];
    const Prepared& prepared = prepared_[row.polygon];
    // (Inlined in both loops below: as a call per edge element it cost 2 % of a frame's
    // instructions.)
    auto partial = [&](int x) __attribute__((always_inline)) {
      if (closed.covered(x)) return;
      if (!built) build_band(band, row.polygon, y), built = 1;
      const double area = band.area(x);
      if (!(area > 0.0)) return;
      // The two commonest shares, as add_fragment gives them (an element not closed is
      // not whole, and its weight is below 1), both partly inside: an element's first
      // share, and its second, across an edge from the first while nothing is drawn.
      // add_fragment keeps both cases too: a face resolved by depth comes only through
      // it, and it reaches the second case in one more way, after a put-off mask that
      // turned out to hold no sample was drawn. (Taking them here saves 1.6 % of
      // valley-wide's first frame's instructions over add_fragment inlined everywhere.)
      if (const auto w = static_cast<float>(area); area < 1.0 - 1e-9 && w < 1.0f) {
        ElementState& state = state_[at(x, y)];
        if (!touched.covered(x)) {
          if (w > 0.0f) {
            state = {0, w, row.polygon, none};
            touched.cover(x);
            out.push_back({x, 1, std::clamp(row.tone_at(x), prepared.tmin, prepared.tmax),
                           row.gradient, row.polygon, w, true});
            return;
          }
        } else if (state.pending != none && state.pending2 == none && state.mask == 0 &&
                   across_edge(state.pending, row.polygon)) {
          deferred_[static_cast<std::size_t>(y)].cover(x);
          const float share = std::min(w, 1.0f - state.weight);
          state.pending2 = row.polygon;
          state.weight += share;
          if (state.weight >= 1.0f) full_[static_cast<std::size_t>(y)].cover(x);
          if (share > 0.0f)
            out.push_back({x, 1, std::clamp(row.tone_at(x), prepared.tmin, prepared.tmax),
                           row.gradient, row.polygon, share, true});
          return;
        }
      }
      add_fragment(row, x, y, area, out);
    };
    const int full_last = std::clamp(row.full_last, a, b);
    const int full_first = std::clamp(row.full_first, a, full_last);
    int x = a;
    for (; x < full_first; ++x) partial(x);
    while (x < full_last) {
      // Elements wholly inside: runs not yet touched become one span; elements other
      // polygons cover wholly are skipped; the rest get a whole fragment.
      const int untouched = touched_[y].next_free(x);
      for (x = whole_[y].next_free(x); x < std::min(untouched, full_last);
           x = whole_[y].next_free(x + 1))
        add_fragment(row, x, y, 1.0, out);
      x = untouched;
      if (x >= full_last) break;
      const int end = touched_[y].next_covered(x, full_last);
      touched_[y].cover(x, end);
      whole_[y].cover(x, end);
      full_[y].cover(x, end);
      out.push_back({x, end - x, row.tone_at(x), row.gradient, row.polygon, 1.0f, false});
      x = end;
    }
    for (x = full_last; x < b; ++x) partial(x);
  }

  void aa_in_order(int y, std::vector<Span>& out) {
    for (const Row& row : rows_) {
      char built = 0;
      aa_row(row, y, row.first, row.last, band_, built, out);
    }
  }

  /// How many of the unit's rows touch each element of [lo, hi): elements touched by one
  /// row need no depth comparison.
  void count_rows(int lo, int hi) {
    count_.assign(static_cast<std::size_t>(hi - lo) + 1, 0);
    for (const Row& r : rows_) {
      ++count_[static_cast<std::size_t>(r.first - lo)];
      --count_[static_cast<std::size_t>(r.last - lo)];
    }
    for (std::size_t i = 1; i < count_.size(); ++i) count_[i] += count_[i - 1];
  }

  /// Row r's share of element x: whole inside its full range, else its area from the
  /// edges of its polygon clipped to the line (the same sums as `aa_row`'s).
  void aa_element(std::size_t r, int x, int y, std::vector<Span>& out, const Shared* shared) {
    const Row& row = rows_[r];
    if (x >= row.full_first && x < row.full_last) {
      add_fragment(row, x, y, 1.0, out, shared);
      return;
    }
    if (full_[static_cast<std::size_t>(y)].covered(x)) return;  // as in aa_row
    if (!band_built_[r]) {
      band_built_[r] = 1;
      build_band(row_bands_[r], row.polygon, y);
    }
    const double area = row_bands_[r].area(x);
    if (area > 0.0) add_fragment(row, x, y, area, out, shared);
  }

  void aa_by_depth(int y, std::vector<Span>& out) {
    int lo = camera_.width, hi = 0;
    for (const Row& r : rows_) lo = std::min(lo, r.first), hi = std::max(hi, r.last);
    count_rows(lo, hi);
    entries_.clear();
    if (row_bands_.size() < rows_.size()) row_bands_.resize(rows_.size());
    band_built_.assign(rows_.size(), 0);
    // Elements of one row only need no depth: each maximal run of them is drawn as in
    // list order; the others are sorted by depth, element by element.
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (int x = rows_[r].first; x < rows_[r].last;) {
        int end = x;
        while (end < rows_[r].last && count_[static_cast<std::size_t>(end - lo)] == 1) ++end;
        if (end > x) {
          aa_row(rows_[r], y, x, end, row_bands_[r], band_built_[r], out);
          x = end;
          continue;
        }
        entries_.push_back({x, depth_at(view_.polygons[rows_[r].polygon], camera_, x, y), r});
        ++x;
      }
    if (entries_.empty()) return;
    // Each element's rows front to back, by their depths at its centre: the entries are
    // put in element order by counting (an element of several rows has one entry per row,
    // `count_`, in row order), and each element's are sorted by insertion, stably, as it
    // is drawn.
    starts_.resize(static_cast<std::size_t>(hi - lo));
    for (std::size_t i = 0, sum = 0; i < starts_.size(); ++i) {
      starts_[i] = static_cast<std::uint32_t>(sum);
      if (count_[i] > 1) sum += static_cast<std::size_t>(count_[i]);
    }
    by_element_.resize(entries_.size());
    for (const Entry& e : entries_) by_element_[starts_[static_cast<std::size_t>(e.x - lo)]++] = e;
    entries_.swap(by_element_);
    for (std::size_t first = 0; first < entries_.size();) {
      const int x = entries_[first].x;
      const std::size_t end =
          first + static_cast<std::size_t>(count_[static_cast<std::size_t>(x - lo)]);
      for (std::size_t i = first + 1; i < end; ++i) {
        const Entry e = entries_[i];
        const ProjectedPolygon& pe = view_.polygons[rows_[e.row].polygon];
        std::size_t j = i;
        for (; j > first && in_front(pe, e.u, view_.polygons[rows_[entries_[j - 1].row].polygon],
                                     entries_[j - 1].u);
             --j)
          entries_[j] = entries_[j - 1];
        entries_[j] = e;
      }
      // Where no two of them change places inside the element, the order at its centre
      // holds all over it. Where two do, the centre may lie beyond the line where they
      // cross (a face hidden behind a nearer one, meeting it along an edge through the
      // element, is the nearer beyond that edge; a wall entering the ground): those two
      // are told which of their common samples the other holds in front of them, and
      // the rest keeps the order at the centre, which holds for each pair of the rest.
      // (Two on the two sides of an edge they share hold no sample in common.)
      bool crossing = false;
      for (std::size_t i = first; i < end; ++i) {
        const std::uint32_t pi = rows_[entries_[i].row].polygon;
        for (std::size_t j = i + 1; j < end; ++j) {
          const std::uint32_t pj = rows_[entries_[j].row].polygon;
          if (order_over(inverse_[pi], inverse_[pj], x, x + 1.0, y, y + 1.0) != 0 ||
              across_edge(pi, pj))
            continue;
          if (!crossing) shared_.assign(end - first, Shared{});
          crossing = true;
          resolve_samples(first, i, j, x, y);
        }
      }
      for (std::size_t i = first; i < end; ++i) {
        const Shared* shared = crossing ? &shared_[i - first] : nullptr;
        aa_element(entries_[i].row, x, y, out, shared && shared->hidden ? shared : nullptr);
      }
      first = end;
    }
  }

  struct PairAnswer {
    std::uint32_t a = none, b = none;
    bool opposite = false;
  };
  std::array<PairAnswer, 256> pairs_{};

  struct Best {
    int row = -1;
    double u = 0.0;
  };
  struct Entry {
    int x;
    double u;  ///< depth at the element's centre
    std::size_t row;
  };

  /// Entries i and j of element (x, y), whose entries start at `first` (`shared_`), and
  /// which change places inside it: each told which of their common samples the other
  /// holds in front of it (`Shared::hidden`), over the box of those samples where one is
  /// in front all over it, else sample by sample.
  void resolve_samples(std::size_t first, std::size_t i, std::size_t j, int x, int y) {
    for (const std::size_t k : {i, j}) {
      Shared& e = shared_[k - first];
      if (!e.masked)
        e.samples = sample_mask(prepared_[rows_[entries_[k].row].polygon], x, y), e.masked = true;
    }
    Shared& a = shared_[i - first];
    Shared& b = shared_[j - first];
    const std::uint64_t common = a.samples & b.samples;
    if (common == 0) return;
    const int order = pair_order(entries_[i], entries_[j], common, y);
    const std::uint64_t a_front = order > 0   ? common
                                  : order < 0 ? 0
                                              : front_samples(entries_[i], entries_[j], common, y);
    b.hidden |= a_front;
    a.hidden |= common & ~a_front;
  }

  /// Of the samples `common` to entries a and b (of an element of line y), those where
  /// a is in front of b.
  [[nodiscard]] std::uint64_t front_samples(const Entry& a, const Entry& b, std::uint64_t common,
                                            int y) const {
    const ProjectedPolygon& pa = view_.polygons[rows_[a.row].polygon];
    const ProjectedPolygon& pb = view_.polygons[rows_[b.row].polygon];
    std::uint64_t out = 0;
    for (std::uint64_t m = common; m != 0; m &= m - 1) {
      const int bit = std::countr_zero(m);
      const double px = a.x + (bit % samples_per_side + 0.5) / samples_per_side;
      const double py = y + (bit / samples_per_side + 0.5) / samples_per_side;
      if (in_front(pa, depth_at_point(pa, camera_, px, py), pb,
                   depth_at_point(pb, camera_, px, py)))
        out |= std::uint64_t{1} << bit;
    }
    return out;
  }

  /// Which of entries a and b (of an element of line y) is in front over their
  /// `common` samples (not none): +1 a, −1 b, 0 where they change places among them
  /// (over the box of those samples; within in_front's tolerance of each other there,
  /// its answer at their mean).
  [[nodiscard]] int pair_order(const Entry& a, const Entry& b, std::uint64_t common, int y) const {
    const ProjectedPolygon& pa = view_.polygons[rows_[a.row].polygon];
    const ProjectedPolygon& pb = view_.polygons[rows_[b.row].polygon];
    auto at_mean = [&] {
      const dvec2 c = mask_centre(common);
      return in_front(pa, depth_at_point(pa, camera_, a.x + c.x, y + c.y), pb,
                      depth_at_point(pb, camera_, a.x + c.x, y + c.y))
                 ? 1
                 : -1;
    };
    if ((common & (common - 1)) == 0) return at_mean();  // one sample
    int i0, i1, j0, j1;
    mask_box(common, i0, i1, j0, j1);
    const int order =
        order_over(inverse_[rows_[a.row].polygon], inverse_[rows_[b.row].polygon],
                   a.x + (i0 + 0.5) / samples_per_side, a.x + (i1 + 0.5) / samples_per_side,
                   y + (j0 + 0.5) / samples_per_side, y + (j1 + 0.5) / samples_per_side);
    return order == 2 ? at_mean() : order;
  }

  /// Which of two polygons, with inverse depths ia and ib (`inverse_`), is in front over
  /// the screen's box [x0, x1] × [y0, y1]: +1 a, −1 b, 0 where they change places inside
  /// it, 2 where they are within in_front's tolerance of each other all over it (its
  /// answer then holds at any one point). The inverse of a plane's depth is linear on
  /// the screen, so its difference is largest and smallest at the box's corners.
  [[nodiscard]] static int order_over(const dvec3& ia, const dvec3& ib, double x0, double x1,
                                      double y0, double y1) {
    const dvec3 d = ia - ib;  // a is the nearer where d's function is > 0
    const double lo = d.x + std::min(d.y * x0, d.y * x1) + std::min(d.z * y0, d.z * y1);
    const double hi = d.x + std::max(d.y * x0, d.y * x1) + std::max(d.z * y0, d.z * y1);
    const double xm = (x0 + x1) / 2, ym = (y0 + y1) / 2;
    const double tolerance = 1e-5 * std::max(std::abs(ia.x + ia.y * xm + ia.z * ym),
                                             std::abs(ib.x + ib.y * xm + ib.z * ym));
    if (lo > tolerance) return 1;
    if (hi < -tolerance) return -1;
    if (lo >= -tolerance && hi <= tolerance) return 2;
    return 0;
  }

  std::vector<Shared> shared_;  ///< per entry of the element aa_by_depth is drawing

  const View& view_;
  const Camera& camera_;
  bool antialias_;
  std::vector<Prepared> prepared_;
  std::vector<dvec3> inverse_;  ///< per polygon: 1 / depth = x + y · px + z · py on the screen
  std::vector<Edge> edges_;     ///< every prepared polygon's edges
  std::vector<std::size_t> edge_first_;            ///< per polygon: its first edge in edges_
  std::vector<std::pair<int, int>> line_range_;    ///< per polygon: lines [first, second)
  std::vector<std::pair<int, int>> column_range_;  ///< per polygon: columns it can touch
  std::vector<std::size_t> bucket_start_, fill_;
  std::vector<std::uint32_t> buckets_;
  std::vector<std::uint32_t> open_;  ///< the unit's polygons not wholly behind closed elements
  CoverageLines coverage_;           ///< point: per line, elements assigned
  std::vector<Section> sections_;    ///< AA: per polygon, its extent at the bottom of its last line
  BandEdges band_;
  std::vector<BandEdges> row_bands_;  ///< AA by depth: per row of the line, its clipped edges
  std::vector<char> band_built_;
  CoverageLines touched_;            ///< AA: per line, elements with a share (weight, mask valid)
  CoverageLines whole_;              ///< AA: elements wholly covered
  CoverageLines deferred_;           ///< AA: elements whose pending polygon's mask was put off
  CoverageLines full_;               ///< AA: elements no later polygon adds to (weight 1)
  std::vector<ElementState> state_;  ///< AA: per element (y · width + x)
  std::vector<Row> rows_;
  std::vector<std::vector<Span>> lines_;        ///< per line, its spans in the order written
  static constexpr std::size_t few_spans = 16;  ///< finish: sorted by insertion up to this many
  std::vector<std::uint32_t> ends_;  ///< finish: per element of a line, where its spans start
  std::vector<std::uint64_t> keys_;  ///< finish: per span of a line of few, its element and place
  std::vector<Span> line_sorted_;    ///< finish: a line's spans in element order
  std::vector<Best> best_;
  std::vector<int> count_;
  std::vector<Entry> entries_;
  std::vector<Entry> by_element_;      ///< aa_by_depth: the entries in element order
  std::vector<std::uint32_t> starts_;  ///< aa_by_depth: per element, where its entries go
};

}  // namespace

VideoAssembler assemble(const View& view, const Camera& camera, bool antialias) {
  // A view built by hand (tests) may have no units: then one unit per polygon.
  if (view.units.empty() && !view.polygons.empty()) {
    View with_units;
    with_units.polygons = view.polygons;
    for (std::uint32_t p = 0; p < view.polygons.size(); ++p)
      with_units.units.push_back({p, 1, false});
    return assemble(with_units, camera, antialias);
  }
  FrameScanner scanner(view, camera, antialias);
  scanner.scan_units(0);
  return scanner.finish();
}

VisibleFrame render_visible(const Environment& env, const SceneTones& tones, const Camera& camera,
                            const ViewOptions& options, bool antialias, bool occlusion) {
  VisibleFrame out;
  out.view.stats.faces = static_cast<int>(env.faces.size());
  FrameScanner scanner(out.view, camera, antialias);
  ViewBuilder builder(env, tones, camera, options);
  std::size_t scanned = 0;
  while (builder.next(out.view, occlusion ? &scanner : nullptr)) {
    scanner.scan_units(scanned);
    scanned = out.view.units.size();
  }
  out.vas = scanner.finish();
  return out;
}

void point_visibility(const VideoAssembler& vas, const View& view, const Camera& camera,
                      FaceIdImage& face, DepthImage& depth) {
  face = FaceIdImage(vas.width, vas.height, no_face);
  depth = DepthImage(vas.width, vas.height, std::numeric_limits<float>::infinity());
  for (int y = 0; y < vas.height; ++y) {
    const double sy = (1.0 - (y + 0.5) * 2.0 / vas.height) * camera.tan_half_v;
    for (const Span& span : vas.line(y)) {
      const ProjectedPolygon& poly = view.polygons[span.polygon];
      for (int x = span.first; x < span.first + span.count; ++x) {
        const double sx = ((x + 0.5) * 2.0 / vas.width - 1.0) * camera.tan_half_h;
        face.at(x, y) = poly.face;
        depth.at(x, y) =
            static_cast<float>(depth_at(poly, camera, x, y) * std::sqrt(1.0 + sx * sx + sy * sy));
      }
    }
  }
}

}  // namespace aeoss
