// Expansion (scan.hpp): the Video Assembler's spans into tone, depth and face-id images,
// with fog per element.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "scan/scan.hpp"

namespace aeoss {

double fog_factor(double distance, double half_distance) {
  if (!std::isfinite(half_distance) || half_distance <= 0.0) return 1.0;
  return std::exp(-std::log(2.0) / half_distance * distance);
}

namespace {

/// exp2(x) for x <= 0 in float, branch-free so that span loops vectorize: 2^i by the
/// exponent bits, 2^f on [0, 1) by a degree-5 polynomial fitted to the relative error
/// (Remez); measured against exp2 in double over [−100, 0], the relative error is below
/// 1.9e-7, about 1.5 units in the last place.
inline float exp2_nonpositive(float x) {
  x = std::max(x, -126.0f);
  const float whole = std::floor(x);  // one rounding instruction where the machine has it
  const int i = static_cast<int>(whole);
  const float f = x - whole;
  const float p =
      1.0f +
      f * (0.693151312f +
           f * (0.24016445f + f * (0.0557999131f + f * (0.00901703028f + f * 0.00186713008f))));
  const std::int32_t bits = (i + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

/// A face's plane in station point coordinates, in float: n · (1, sx, sy) · u = offset
/// along the ray through tangents (sx, sy).
struct Plane {
  float nx, ny, nz, offset;
};

/// What an element's distance and fogged tone along one span depend on.
struct SpanFog {
  Plane plane;
  float sx0, dsx, sy;  ///< tangents of the first element's ray; step per element
  float near;
  float tone, gradient;       ///< before fog
  float fog_tone, per_metre;  ///< F = 2^(−d · per_metre)
};

/// Distance along the ray (sx, sy) to the plane: u from the plane, at least the near
/// distance, times the ray's length.
inline float ray_distance(float nx, float ny, float nz, float offset, float sx, float sy,
                          float near) {
  const float u = std::max(offset / (nx + ny * sx + nz * sy), near);
  return u * std::sqrt(1.0f + sx * sx + sy * sy);
}

/// Distance of element i of the span.
inline float span_distance(const SpanFog& s, int i) {
  const Plane& p = s.plane;
  return ray_distance(p.nx, p.ny, p.nz, p.offset, s.sx0 + s.dsx * static_cast<float>(i), s.sy,
                      s.near);
}

/// Floats in the widest vector the loops below are built for (AVX-512).
constexpr int vector_floats = 16;

// The clones compute the same values: every operation is an exactly rounded IEEE one
// and the module is built with -ffp-contract=off (no fused multiply-adds).

/// A whole span: tones with exact fog, distances, the face and full coverage.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void exact_fog_span(
    const SpanFog& s, int n, unsigned face_id, float* __restrict tone, float* __restrict depth,
    unsigned* __restrict face, float* __restrict cover) {
  for (int i = 0; i < n; ++i) {
    const float d = span_distance(s, i);
    const float t = s.tone + s.gradient * static_cast<float>(i);
    tone[i] = s.fog_tone + (t - s.fog_tone) * exp2_nonpositive(-d * s.per_metre);
    depth[i] = d;
    face[i] = face_id;
    cover[i] = 1.0f;
  }
}

/// The same with fog exact at the span's ends (n elements), linear in between, for
/// `run` elements.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void linear_fog_span(
    const SpanFog& s, int n, int run, unsigned face_id, float* __restrict tone,
    float* __restrict depth, unsigned* __restrict face, float* __restrict cover) {
  const float f0 = exp2_nonpositive(-span_distance(s, 0) * s.per_metre);
  const float f1 = exp2_nonpositive(-span_distance(s, n - 1) * s.per_metre);
  const float df = (f1 - f0) / static_cast<float>(n - 1);
  for (int i = 0; i < run; ++i) {
    const float t = s.tone + s.gradient * static_cast<float>(i);
    tone[i] = s.fog_tone + (t - s.fog_tone) * (f0 + df * static_cast<float>(i));
    depth[i] = span_distance(s, i);
    face[i] = face_id;
    cover[i] = 1.0f;
  }
}

/// A line's edge fragments, one entry each: what their distances depend on.
struct Fragments {
  std::vector<float> nx, ny, nz, offset, sx;
  std::vector<float> distance, fog;  ///< results: distance and fog factor F
  void resize(std::size_t n) {
    for (std::vector<float>* v : {&nx, &ny, &nz, &offset, &sx, &distance, &fog}) v->resize(n);
  }
};

/// Distances and fog factors of n fragments on the line through sy, in one pass (the
/// same operations as for an element of a span).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void fragment_fog(
    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
    const float* __restrict offset, const float* __restrict sx, int n, float sy, float near,
    float per_metre, float* __restrict distance, float* __restrict fog) {
  for (int i = 0; i < n; ++i) {
    const float d = ray_distance(nx[i], ny[i], nz[i], offset[i], sx[i], sy, near);
    distance[i] = d;
    fog[i] = exp2_nonpositive(-d * per_metre);
  }
}

}  // namespace

ToneFrame expand(const VideoAssembler& vas, const View& view, const Camera& camera,
                 const Conditions& conditions, FogMode fog) {
  const float inf = std::numeric_limits<float>::infinity();
  const int w = vas.width, h = vas.height;
  // Every element is written once below (sky where no span is), so the images start unset.
  ToneFrame out{ToneImage(w, h, unset), DepthImage(w, h, unset), FaceIdImage(w, h, unset),
                Image<float>(w, h, unset)};
  const bool fogged =
      std::isfinite(conditions.fog.half_distance) && conditions.fog.half_distance > 0.0;
  // F = exp(−k·d) = 2^(−d / half_distance).
  const float per_metre = fogged ? static_cast<float>(1.0 / conditions.fog.half_distance) : 0.0f;
  const auto fog_tone = static_cast<float>(conditions.fog.tone);
  const auto sky = static_cast<float>(conditions.sky_tone);
  const auto near = static_cast<float>(camera.near);
  const float dsx = static_cast<float>(2.0 * camera.tan_half_h / w);
  // The tangent of each column's rays, and each polygon's plane.
  std::vector<float> column_sx(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x)
    column_sx[static_cast<std::size_t>(x)] =
        static_cast<float>(((x + 0.5) * 2.0 / w - 1.0) * camera.tan_half_h);
  std::vector<Plane> planes;
  planes.reserve(view.polygons.size());
  std::vector<unsigned> faces;  // each polygon's face, side by side
  faces.reserve(view.polygons.size());
  for (const ProjectedPolygon& poly : view.polygons) {
    faces.push_back(poly.face);
    planes.push_back({static_cast<float>(poly.normal.x), static_cast<float>(poly.normal.y),
                      static_cast<float>(poly.normal.z), static_cast<float>(poly.offset)});
  }
  Fragments fragments;

  for (int y = 0; y < h; ++y) {
    const float sy = static_cast<float>((1.0 - (y + 0.5) * 2.0 / h) * camera.tan_half_v);
    float* tone_row = out.tone.row(y);
    float* depth_row = out.depth.row(y);
    unsigned* face_row = out.face.row(y);
    float* cover_row = out.coverage.row(y);
    const std::span<const Span> spans = vas.line(y);

    // The fragments' distances and fog factors first, all at once: room for as many
    // as the line has spans, in whole vectors, the count rounded up and the rest a copy
    // of the first.
    if (fragments.nx.size() < spans.size() + vector_floats)
      fragments.resize(spans.size() + vector_floats);
    std::size_t k = 0;
    for (const Span& span : spans) {
      if (!span.fragment) continue;
      const Plane& p = planes[span.polygon];
      fragments.nx[k] = p.nx, fragments.ny[k] = p.ny, fragments.nz[k] = p.nz,
      fragments.offset[k] = p.offset;
      fragments.sx[k++] = column_sx[static_cast<std::size_t>(span.first)];
    }
    const std::size_t padded = (k + vector_floats - 1) / vector_floats * vector_floats;
    for (; k < padded; ++k) {
      fragments.nx[k] = fragments.nx[0], fragments.ny[k] = fragments.ny[0],
      fragments.nz[k] = fragments.nz[0];
      fragments.offset[k] = fragments.offset[0], fragments.sx[k] = fragments.sx[0];
    }
    fragment_fog(fragments.nx.data(), fragments.ny.data(), fragments.nz.data(),
                 fragments.offset.data(), fragments.sx.data(), static_cast<int>(padded), sy, near,
                 per_metre, fragments.distance.data(), fragments.fog.data());

    int written = 0;  // elements [0, written) of the line are set
    auto sky_until = [&](int end) {
      if (end <= written) return;
      std::fill(tone_row + written, tone_row + end, sky);
      std::fill(depth_row + written, depth_row + end, inf);
      std::fill(face_row + written, face_row + end, no_face);
      std::fill(cover_row + written, cover_row + end, 0.0f);
      written = end;
    };
    k = 0;
    for (std::size_t s = 0; s < spans.size();) {
      const Span& span = spans[s];
      sky_until(span.first);
      if (span.fragment) {
        // An edge element's fragments (adjacent: the line is in element order), blended
        // front to back and with the sky for what they leave uncovered.
        const int x = span.first;
        // The face and distance are the first largest share's, chosen without branches.
        float tone = 0.0f, weight = 0.0f, best = 0.0f;
        std::size_t best_k = k;
        std::uint32_t best_polygon = spans[s].polygon;
        for (; s < spans.size() && spans[s].fragment && spans[s].first == x; ++s, ++k) {
          const Span& fragment = spans[s];
          tone += fragment.coverage * (fog_tone + (fragment.tone - fog_tone) * fragments.fog[k]);
          weight += fragment.coverage;
          const bool larger = fragment.coverage > best;
          best = larger ? fragment.coverage : best;
          best_k = larger ? k : best_k;
          best_polygon = larger ? fragment.polygon : best_polygon;
        }
        if (weight > 0.0f) {
          const float covered = std::min(weight, 1.0f);
          tone_row[x] = tone + (1.0f - covered) * sky;
          cover_row[x] = covered;
          face_row[x] = faces[best_polygon];
          depth_row[x] = fragments.distance[best_k];
        } else {
          tone_row[x] = sky, depth_row[x] = inf, face_row[x] = no_face, cover_row[x] = 0.0f;
        }
        written = std::max(written, x + 1);
        continue;
      }
      const SpanFog sf{planes[span.polygon],
                       column_sx[static_cast<std::size_t>(span.first)],
                       dsx,
                       sy,
                       near,
                       span.tone,
                       span.gradient,
                       fog_tone,
                       per_metre};
      const int n = span.count, x = span.first;
      // The span's elements, and past them up to a whole number of vectors where the
      // line has room: those elements belong to later spans (or the sky), which write
      // them again, so the loops need no scalar remainder.
      const int run = std::min(w - x, (n + vector_floats - 1) / vector_floats * vector_floats);
      const unsigned face_id = faces[span.polygon];
      if (fog == FogMode::per_span_linear && n > 1)
        linear_fog_span(sf, n, run, face_id, tone_row + x, depth_row + x, face_row + x,
                        cover_row + x);
      else
        exact_fog_span(sf, run, face_id, tone_row + x, depth_row + x, face_row + x, cover_row + x);
      written = std::max(written, x + n);
      ++s;
    }
    sky_until(w);
  }
  return out;
}

}  // namespace aeoss
