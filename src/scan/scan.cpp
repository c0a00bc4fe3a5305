#include "scan/scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aeoss {

double fog_factor(double distance, double half_distance) {
  if (!std::isfinite(half_distance) || half_distance <= 0.0) return 1.0;
  return std::exp(-std::log(2.0) / half_distance * distance);
}

namespace {

/// A polygon's covered elements on one scan line, [first, last).
struct Extent {
  int first = std::numeric_limits<int>::max();
  int last = std::numeric_limits<int>::min();
};

/// For each scan line the polygon touches, the elements whose centres it covers.
/// An edge is crossed by centre row y if min(y0,y1) <= y+0.5 < max(y0,y1); the crossing
/// x is computed from the endpoints in a canonical order, so a shared edge gives the
/// same x to both its polygons. Centre x+0.5 is covered if left <= x+0.5 < right.
void polygon_extents(const ProjectedPolygon& poly, int width, int height, int& y_begin,
                     std::vector<Extent>& rows) {
  double ymin = poly.corners[0].y, ymax = ymin;
  for (const ScreenVertex& c : poly.corners) {
    ymin = std::min(ymin, c.y);
    ymax = std::max(ymax, c.y);
  }
  y_begin = std::max(0, static_cast<int>(std::ceil(ymin - 0.5)));
  const int y_end = std::min(height, static_cast<int>(std::ceil(ymax - 0.5)));
  rows.assign(static_cast<std::size_t>(std::max(0, y_end - y_begin)), Extent{});
  if (rows.empty()) return;
  std::vector<double> lo(rows.size(), std::numeric_limits<double>::infinity());
  std::vector<double> hi(rows.size(), -std::numeric_limits<double>::infinity());
  const std::size_t n = poly.corners.size();
  for (std::size_t i = 0; i < n; ++i) {
    ScreenVertex a = poly.corners[i], b = poly.corners[(i + 1) % n];
    if (a.y == b.y) continue;
    if (b.y < a.y || (b.y == a.y && b.x < a.x)) std::swap(a, b);
    const int r0 = std::max(y_begin, static_cast<int>(std::ceil(a.y - 0.5)));
    const int r1 = std::min(y_end, static_cast<int>(std::ceil(b.y - 0.5)));
    const double slope = (b.x - a.x) / (b.y - a.y);
    for (int y = r0; y < r1; ++y) {
      const double x = a.x + (y + 0.5 - a.y) * slope;
      const auto r = static_cast<std::size_t>(y - y_begin);
      lo[r] = std::min(lo[r], x);
      hi[r] = std::max(hi[r], x);
    }
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!(lo[r] < hi[r])) continue;
    const double first = std::ceil(lo[r] - 0.5), last = std::ceil(hi[r] - 0.5);
    rows[r].first = static_cast<int>(std::clamp(first, 0.0, static_cast<double>(width)));
    rows[r].last = static_cast<int>(std::clamp(last, 0.0, static_cast<double>(width)));
  }
}

/// "Next uncovered element" per scan line: a path-compressed forest over elements, so
/// that front-to-back writing touches each element once.
class CoverageLine {
 public:
  explicit CoverageLine(int width) : next_(static_cast<std::size_t>(width) + 1) {
    for (std::size_t i = 0; i < next_.size(); ++i) next_[i] = static_cast<int>(i);
  }
  int find(int x) {
    int root = x;
    while (next_[static_cast<std::size_t>(root)] != root) root = next_[static_cast<std::size_t>(root)];
    while (next_[static_cast<std::size_t>(x)] != root) {
      const int up = next_[static_cast<std::size_t>(x)];
      next_[static_cast<std::size_t>(x)] = root;
      x = up;
    }
    return root;
  }
  void cover(int x) { next_[static_cast<std::size_t>(x)] = x + 1; }

 private:
  std::vector<int> next_;
};

}  // namespace

VideoAssembler assemble(const View& view, int width, int height) {
  VideoAssembler vas;
  vas.width = width;
  vas.height = height;
  vas.lines.resize(static_cast<std::size_t>(height));
  // Bucket each polygon's extents by scan line, keeping priority order within a line.
  struct Entry {
    std::uint32_t polygon;
    Extent extent;
  };
  std::vector<std::vector<Entry>> buckets(static_cast<std::size_t>(height));
  std::vector<Extent> rows;
  for (std::uint32_t p = 0; p < view.polygons.size(); ++p) {
    int y0 = 0;
    polygon_extents(view.polygons[p], width, height, y0, rows);
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (rows[r].first < rows[r].last)
        buckets[static_cast<std::size_t>(y0) + r].push_back({p, rows[r]});
  }
  for (int y = 0; y < height; ++y) {
    CoverageLine coverage(width);
    std::vector<Span>& line = vas.lines[static_cast<std::size_t>(y)];
    for (const Entry& e : buckets[static_cast<std::size_t>(y)]) {
      const ProjectedPolygon& poly = view.polygons[e.polygon];
      int x = coverage.find(e.extent.first);
      while (x < e.extent.last) {
        const int start = x;
        while (x < e.extent.last && coverage.find(x) == x) coverage.cover(x++);
        // Flat-shaded faces carry no gradient; curved faces (vertex tones) will.
        line.push_back({start, x - start, poly.tone, 0.0f, e.polygon});
        x = coverage.find(x);
      }
    }
    std::sort(line.begin(), line.end(),
              [](const Span& a, const Span& b) { return a.first < b.first; });
  }
  return vas;
}

ToneFrame expand(const VideoAssembler& vas, const View& view, const Camera& camera,
                 const Conditions& conditions) {
  const float inf = std::numeric_limits<float>::infinity();
  ToneFrame out{ToneImage(vas.width, vas.height, static_cast<float>(conditions.sky_tone)),
                DepthImage(vas.width, vas.height, inf), FaceIdImage(vas.width, vas.height, no_face)};
  const double fog_tone = conditions.fog.tone;
  const double half = conditions.fog.half_distance;
  for (int y = 0; y < vas.height; ++y) {
    // Station point direction of the element centre: (1, sx, sy).
    const double sy = (1.0 - (y + 0.5) * 2.0 / vas.height) * camera.tan_half_v;
    for (const Span& span : vas.lines[static_cast<std::size_t>(y)]) {
      const ProjectedPolygon& poly = view.polygons[span.polygon];
      for (int i = 0; i < span.count; ++i) {
        const int x = span.first + i;
        const double sx = ((x + 0.5) * 2.0 / vas.width - 1.0) * camera.tan_half_h;
        // Depth along the boresight where the element's ray meets the face's plane.
        const double denom = poly.normal.x + poly.normal.y * sx + poly.normal.z * sy;
        double u = denom != 0.0 ? poly.offset / denom : camera.near;
        if (!(u >= camera.near)) u = camera.near;  // edge-on or numerically behind: nearest
        const double distance = u * std::sqrt(1.0 + sx * sx + sy * sy);
        const double tone = span.tone + span.gradient * static_cast<float>(i);
        const double fogged = fog_tone + (tone - fog_tone) * fog_factor(distance, half);
        const std::size_t k = out.tone.index(x, y);
        out.tone.pixels[k] = static_cast<float>(fogged);
        out.depth.pixels[k] = static_cast<float>(distance);
        out.face.pixels[k] = poly.face;
      }
    }
  }
  return out;
}

}  // namespace aeoss
