#pragma once
/// Frame 3: from projected polygons in priority order to one scan line at a time.
///
/// `assemble` builds the Video Assembler (VAS): for each scan line an ordered list of
/// spans (first element, element count, tone, tonal gradient, face), written front to
/// back so that an element already covered is never written again. Coverage is point
/// sampled at pixel centres (x + 0.5, y + 0.5) under a top-left fill rule: a centre on
/// a polygon's left or top edge is inside, on its right or bottom edge outside, so
/// polygons sharing an edge cover each pixel along it exactly once.
///
/// `expand` turns the VAS into images, as the seed's video generation does: the tone
/// listed for the first element, incremented by the gradient for each next element.
/// It adds the per-pixel distance from the sensor (exact, from the face's plane) and
/// fog:  tone → fog + (tone − fog) · exp(−k·d),  k = ln 2 / half_distance.
/// Elements no face covers show the sky tone, depth infinity and face `no_face`.
#include <cstdint>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/image.hpp"
#include "view/view.hpp"

namespace aeoss {

struct Span {
  int first = 0;         ///< first element
  int count = 0;         ///< elements
  float tone = 0.0f;     ///< tone of the first element
  float gradient = 0.0f; ///< tone change per element
  std::uint32_t polygon = 0;  ///< index into View::polygons
};

struct VideoAssembler {
  int width = 0;
  int height = 0;
  std::vector<std::vector<Span>> lines;  ///< per scan line, spans in ascending element order
};

struct ToneFrame {
  ToneImage tone;
  DepthImage depth;
  FaceIdImage face;
};

VideoAssembler assemble(const View& view, int width, int height);
ToneFrame expand(const VideoAssembler& vas, const View& view, const Camera& camera,
                 const Conditions& conditions);

/// The fog factor F = exp(−k·d) with k = ln 2 / half_distance (1: no fog).
double fog_factor(double distance, double half_distance);

}  // namespace aeoss
