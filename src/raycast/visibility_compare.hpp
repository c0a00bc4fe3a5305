#pragma once
/// The comparison of two visibility answers for one frame: the scan-line renderer's
/// face-id and depth images against Embree's, element by element.
///
/// Every element falls in exactly one class:
/// - agree: the same face id (or both see sky);
/// - edge: the ids differ and the element lies within one element of a projected edge
///   in either result — its 3×3 neighbourhood (clipped at the image border) holds a
///   face id different from its own in the scan-line image or in Embree's. These are
///   expected from sub-pixel rounding of where an edge crosses an element centre and
///   are counted as `edge_disagreement`, not judged. One exception: where the two
///   depths agree within the tolerance below and the two faces are parallel (normals
///   within `coplanar_degrees`: coplanar layers), only the scan-line image's edges
///   count, because rays picking among coplanar faces speckle Embree's image with edges
///   that are not edges of the scene. Faces that are not parallel meet at equal depth
///   only along the line where they intersect (a wall running into the ground), which
///   is an edge of the scene like any other;
/// - otherwise the ids differ in an interior: a real visibility difference, judged by
///   depth. With d_s and d_r the distances each method measures at the element centre
///   (infinity for sky) and the tolerance t = depth_absolute + depth_relative·min(d_s, d_r):
///   - d_r < d_s − t: ray casting found a nearer face; the scan-line's priority order is
///     wrong (`scan_line_wrong`);
///   - d_s < d_r − t: the scan-line drew a nearer face that the ray missed (a hole, a
///     precision loss); ray casting is wrong (`ray_casting_wrong`);
///   - |d_s − d_r| <= t: coplanar layers (a decal on a pad on the ground). Their stated
///     priority decides (Layer: solid over decal over terrain). If the scan-line shows
///     the lower-priority layer it is wrong (`scan_line_wrong`); otherwise — the
///     scan-line follows the priority, or both faces are of the same layer and no
///     priority is stated — the element is `coplanar`: the ray's pick among coplanar
///     faces is the ray-casting failure the priority exists for, not a ray-casting win.
/// `interior_disagreement` = scan_line_wrong + ray_casting_wrong; `coplanar` elements
/// are counted apart from it. `agreement` is agreeing elements over all elements.
///
/// Holes: an edge element where one method sees a face farther (beyond the tolerance)
/// than the other's and that face appears nowhere in the other method's 3×3
/// neighbourhood of the element is an isolated hole in the first method — a ray that
/// slipped between faces sharing an edge or vertex, or a crack in the fill rule.
/// Counted per method (`ray_casting_holes`, `scan_line_holes`), as a subset of
/// `edge_disagreement`. (Sub-element detail one method samples and the other does not
/// is no hole: the farther face, the background, is around it in both.)
///
/// The object pairs responsible: every disagreeing element is charged to the pair
/// (object the scan-line shows, object the ray shows), sky being its own "object".
/// Everything here is a pure function of its inputs: the same images give the same
/// comparison, whatever the threads.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/image.hpp"
#include "raycast/raycast.hpp"

namespace aeoss {

/// Object index standing for the sky (no face seen).
inline constexpr std::uint32_t sky_object = 0xFFFFFFFFu;

enum class PixelClass : std::uint8_t {
  agree = 0,
  edge = 1,
  scan_line_wrong = 2,
  ray_casting_wrong = 3,
  coplanar = 4,
};

struct VisibilityCompareOptions {
  double depth_absolute = 1e-3;  ///< metres
  double depth_relative = 1e-4;  ///< of the nearer distance
  /// Largest angle between the normals of two faces that count as coplanar layers.
  double coplanar_degrees = 10.0;
};

/// Disagreeing elements charged to one pair of objects.
struct ObjectPair {
  std::uint32_t scan_object = sky_object;  ///< what the scan-line shows
  std::uint32_t ray_object = sky_object;   ///< what the ray shows
  std::size_t edge = 0;
  std::size_t scan_line_wrong = 0;
  std::size_t ray_casting_wrong = 0;
  std::size_t coplanar = 0;
  [[nodiscard]] std::size_t interior() const { return scan_line_wrong + ray_casting_wrong; }
  [[nodiscard]] std::size_t total() const { return edge + interior() + coplanar; }
};

struct Comparison {
  std::size_t pixels = 0;
  std::size_t agreeing = 0;
  double agreement = 0.0;  ///< agreeing / pixels (1 for an empty image)
  std::size_t edge_disagreement = 0;
  std::size_t interior_disagreement = 0;  ///< scan_line_wrong + ray_casting_wrong
  std::size_t scan_line_wrong = 0;
  std::size_t ray_casting_wrong = 0;
  std::size_t coplanar = 0;
  std::size_t scan_line_holes = 0;
  std::size_t ray_casting_holes = 0;
  /// Ordered by interior count, then coplanar, then edge (all descending), then by
  /// object indices.
  std::vector<ObjectPair> pairs;
  Image<PixelClass> classes;  ///< per element
};

/// Compares the scan-line result (face id and depth images) with the ray caster's.
/// Both must have the same size. Throws std::invalid_argument otherwise.
Comparison compare_visibility(const Environment& env, const FaceIdImage& scan_face,
                              const DepthImage& scan_depth, const Visibility& ray,
                              const VisibilityCompareOptions& options = {});

/// The anti-aliased comparison: the scan-line renderer's anti-aliased face and depth
/// images (per element the face of largest coverage and its distance at the element's
/// centre) against a supersampled cast (`ray.majority`, the face most of the N×N rays
/// see, and `ray.depth`, its distance at the centre). The classes are those above —
/// edge elements by the 3×3 neighbourhoods, interior disagreement judged by depth.
Comparison compare_antialiased(const Environment& env, const FaceIdImage& scan_face,
                               const DepthImage& scan_depth, const Supersampled& ray,
                               const VisibilityCompareOptions& options = {});

/// Two tone images (0–255) of one frame compared element by element: the scan-line
/// renderer's anti-aliased tones against the supersampled ray-cast tone.
struct ToneDifference {
  std::size_t pixels = 0;
  double sum_squares = 0.0;  ///< Σ (a − b)², tone levels²
  double max_abs = 0.0;      ///< largest |a − b|, tone levels
  std::size_t outliers = 0;  ///< elements with |a − b| > the outlier threshold
  [[nodiscard]] double rmse() const;
  [[nodiscard]] double outlier_fraction() const;
};

/// Compares `a` with `b` (same size, else std::invalid_argument); an element more than
/// `outlier_levels` apart is an outlier.
ToneDifference compare_tones(const ToneImage& a, const ToneImage& b, double outlier_levels = 8.0);

/// Adds `b` into `a` (RMSE and outlier fraction then over both).
void accumulate(ToneDifference& a, const ToneDifference& b);

/// The object's name, or "sky".
std::string object_name(const Environment& env, std::uint32_t object);

/// Adds `b`'s counts into `a` (pairs merged by object indices, order kept as above).
void accumulate(Comparison& a, const Comparison& b);

/// A false-colour picture of the classes, interleaved 8-bit RGB, row-major: agreeing
/// elements in greys that tell the faces of `scan_face` apart (near black for sky),
/// edge disagreement yellow, scan-line wrong red, ray casting wrong blue, coplanar
/// green.
std::vector<std::uint8_t> false_colour(const Comparison& comparison, const FaceIdImage& scan_face);

}  // namespace aeoss
