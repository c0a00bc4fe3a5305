#pragma once
/// Frame 3: from projected polygons in priority order to one scan line at a time.
///
/// `assemble` builds the Video Assembler (VAS): for each scan line an ordered list of
/// spans (first element, element count, tone, tonal gradient, polygon, coverage),
/// written front to back so that an element already covered is never written again.
/// Tones are interpolated down the polygon's edges from its corner tones and along the
/// span by the gradient (the seed's curvature simulation; flat faces have gradient 0).
///
/// Two sampling modes:
/// - point sampled: an element belongs to a polygon when its centre (x + 0.5, y + 0.5)
///   does, under a top-left fill rule — a centre on a left or top edge is inside, on a
///   right or bottom edge outside — so polygons sharing an edge cover every element
///   along it exactly once. This is the mode the Embree cross-check compares.
/// - anti-aliased: elements wholly inside a polygon are spans of coverage 1; elements
///   on its edges get fragments (count 1) whose coverage is the exact area of the
///   polygon inside the element (within 1e-9 of 1: whole), reduced by what nearer polygons already
///   cover there as told by 8×8 sub-element sample masks (the A-buffer's rule): two faces sharing
///   an edge have complementary masks and areas that sum to 1, so no background
///   shows through the seam. An element's coverages never sum to more than 1; the
///   rest is sky.
///
/// Priority units marked `by_depth` (clusters the priority list cannot order) are
/// resolved by depth: among the unit's polygons each element goes to the nearest one
/// at the element's centre, so spans split where the polygons' depths cross (the
/// effect of Watkins' scan-line algorithm, at element resolution). Anti-aliased, an
/// element several of them touch takes their fragments front to back by their depths
/// at its centre. Two whose planes cross inside the element (a solid through the
/// ground, or a face hidden behind a nearer one that meets it along an edge through
/// the element, beyond which the hidden one's plane is the nearer) share its samples
/// instead: each common sample goes to the nearer at it, and each polygon's share is
/// its area times the part of its samples it shows.
///
/// `expand` turns the VAS into images, as the seed's video generation does: the tone
/// listed for the first element, incremented by the gradient for each next element.
/// It adds each element's distance from the sensor (from the face's plane) and fog:
/// tone → fog + (tone − fog) · exp(−k·d), k = ln 2 / half_distance — exact per element,
/// or exact at span ends and linear in between. Elements no face covers show the sky
/// tone, depth infinity and face `no_face`.
#include <cstdint>
#include <span>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/image.hpp"
#include "view/view.hpp"

namespace aeoss {

struct Span {
  int first = 0;              ///< first element
  int count = 0;              ///< elements
  float tone = 0.0f;          ///< tone of the first element, before fog
  float gradient = 0.0f;      ///< tone change per element
  std::uint32_t polygon = 0;  ///< index into View::polygons
  float coverage = 1.0f;      ///< share of each element this span covers
  /// An edge fragment (count 1): blended with the element's other fragments and the
  /// sky; otherwise the span's elements are wholly its polygon's.
  bool fragment = false;
};

struct VideoAssembler {
  int width = 0;
  int height = 0;
  std::vector<Span> spans;              ///< line by line, each line's in ascending element order
  std::vector<std::size_t> line_start;  ///< line y's spans: [line_start[y], line_start[y + 1])

  /// Scan line y's spans.
  [[nodiscard]] std::span<const Span> line(int y) const {
    const auto k = static_cast<std::size_t>(y);
    return {spans.data() + line_start[k], line_start[k + 1] - line_start[k]};
  }
};

struct ToneFrame {
  ToneImage tone;
  DepthImage depth;       ///< distance of the (most-covering) face, metres
  FaceIdImage face;       ///< the face covering the element's centre (point) or most of it (AA)
  Image<float> coverage;  ///< share of the element covered by faces (0 sky … 1)
};

VideoAssembler assemble(const View& view, const Camera& camera, bool antialias = false);

/// Frames 2 and 3 together, lazily: each step of the priority order (`ViewBuilder`) is
/// scanned before the next is projected, and with `occlusion` a cluster or tree node
/// whose bounds project onto closed elements only is never projected. Closed: point
/// sampled, an element a polygon already holds; anti-aliased, an element wholly covered
/// or whose shares sum to 1, so that no later polygon adds to it. Culling so changes no
/// element: the result equals `assemble(build_view(...))` bit for bit (tested).
struct VisibleFrame {
  View view;  ///< the polygons drawn, in priority order, and their units
  VideoAssembler vas;
};
VisibleFrame render_visible(const Environment& env, const SceneTones& tones, const Camera& camera,
                            const ViewOptions& options, bool antialias, bool occlusion = true);
ToneFrame expand(const VideoAssembler& vas, const View& view, const Camera& camera,
                 const Conditions& conditions, FogMode fog = FogMode::exact);

/// Face ids and distances alone from a point-sampled VAS (no tones, no fog).
void point_visibility(const VideoAssembler& vas, const View& view, const Camera& camera,
                      FaceIdImage& face, DepthImage& depth);

/// The fog factor F = exp(−k·d) with k = ln 2 / half_distance (1: no fog).
double fog_factor(double distance, double half_distance);

/// Exact area of a convex screen polygon inside the element (x, y) — its unit square.
double element_coverage(const std::vector<ScreenVertex>& corners, int x, int y);

/// The anti-aliased mode's 8 × 8 sub-element samples of element (x, y) inside a convex
/// screen polygon: bit j·8 + i for the sample at (x + (i + ½)/8, y + (j + ½)/8), a sample
/// on an edge inside under the top-left rule. `portable`: without instruction-set
/// extensions (AVX-512 is used where the machine has it; both give the same bits).
std::uint64_t element_samples(const std::vector<ScreenVertex>& corners, int x, int y,
                              bool portable = false);

}  // namespace aeoss
