#pragma once
/// Ground truth of a frame: what is where, for tools that load it (detection datasets,
/// tracking and acquisition studies).
///
/// Objects. A truth object is a scene object, the `[[object]]` of the scene file: the
/// compiler's convex parts `name`, `name#2`, ... are one truth object `name`. Ids run
/// 1 … N in the environment's object order (0: nothing, the sky); the terrain is an
/// object too (class `terrain`). Classes are the objects' `class` (the scene key, or
/// the model's: building, tank, dome, pad, road, sign, tower, missile, letter,
/// structure), numbered 1 … K in order of first appearance (0: nothing).
///
/// Images, per element: the object and the class of the face that covers most of it
/// (the scan stage's face-id image through face → object), and the range in metres
/// (distance from the sensor to that face, infinity for sky) — the tape's `Z`.
///
/// Per object in view (its projected front faces reach the window), except the terrain:
///  - `bbox`: the box [x, y, width, height] in pixels of the elements whose object it
///    is (its mask), pixel (0,0) top-left; absent when the mask is empty;
///  - `visible_pixels`: the anti-aliased coverage of its faces summed over the frame
///    (the Video Assembler's spans: whole elements count 1, edge fragments their share);
///  - `mask_pixels`: elements in its mask;
///  - `unoccluded_pixels`: the area in pixels of the union of its projected front faces
///    clipped to the near plane and the window, computed exactly (polygon clipping and
///    the union's boundary, `union_area`) from the environment and the camera, so
///    nothing else hides it and no projected-size threshold drops it;
///  - `visible_fraction`: visible over unoccluded pixels, at most 1;
///  - `truncated`: part of it lies outside the window or behind the near plane;
///  - `range`: metres from the sensor to the centre of its bounds; `nearest_range`:
///    the least range over its mask (absent when the mask is empty);
///  - `azimuth`, `elevation`: degrees of its centre from the boresight, azimuth
///    positive to the right, elevation positive up (atan2(v, u), atan2(w, √(u² + v²)));
///  - `below_threshold`: fewer visible pixels than the threshold given.
///  - `segmentation`: its mask, run-length encoded as COCO's uncompressed RLE —
///    `counts` alternate runs of outside and inside elements in column-major order
///    (down the first column, then the next), starting with outside; `size` [h, w].
///
/// Camera, per frame (see docs/ground-truth.md for the conventions in full):
/// intrinsics fx = width / (2 tan_half_h), fy = height / (2 tan_half_v), cx = width / 2,
/// cy = height / 2, in pixels with pixel (0,0)'s top-left corner at (0, 0); the
/// camera frame is x right, y down, z along the boresight (x = v, y = −w, z = u), so
/// that pixel = (fx·x/z + cx, fy·y/z + cy); `world_from_camera` is the 4×4 matrix
/// taking camera-frame points to ENU metres about the scene origin.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "core/id_runs.hpp"
#include "core/image.hpp"
#include "core/math.hpp"

namespace aeoss {

struct VideoAssembler;
struct View;

struct TruthObject {
  std::uint32_t id = 0;        ///< 1-based
  std::string name;            ///< the scene object's name
  std::string category;        ///< its class
  std::uint32_t class_id = 0;  ///< 1-based
  Layer layer = Layer::solid;
  std::vector<std::uint32_t> parts;  ///< Environment::objects of this object
  dvec3 bounds_min{0.0}, bounds_max{0.0};
};

struct TruthLegend {
  std::vector<TruthObject> objects;       ///< objects[id - 1]
  std::vector<std::string> classes;       ///< classes[class_id - 1]
  std::vector<std::uint32_t> id_of_part;  ///< per Environment object: its truth id
  std::vector<char> convex_part;          ///< per Environment object: closed_convex_parts
  /// The truth id of the object face `f` of `env` is part of: `env` is the legend's
  /// environment or a frame's (app/frame_terrain.hpp), whose objects are the same but
  /// whose terrain faces are its own.
  [[nodiscard]] std::uint32_t id_of(const Environment& env, unsigned f) const {
    return id_of_part[env.faces[f].object];
  }
};

TruthLegend make_legend(const Environment& env);
/// `{"objects": [{id, name, class, class_id, layer}], "classes": [{id, name}]}`.
nlohmann::json legend_json(const TruthLegend& legend);

/// Anti-aliased coverage per Environment object, summed over the frame from the VAS.
std::vector<double> part_coverage(const VideoAssembler& vas, const View& view,
                                  std::size_t object_count);

/// Area of the union of convex polygons (any orientation; degenerate ones add nothing):
/// the sum, over every edge, of its pieces that lie in no other polygon, by Green's
/// theorem. Collinear overlapping edges count once when the polygons lie on the same
/// side, not at all when on opposite sides.
double union_area(const std::vector<std::vector<dvec2>>& polygons);

/// What the camera would see of some parts if nothing hid them.
struct Footprint {
  double pixels = 0.0;     ///< area of the projected front faces clipped to the window
  bool truncated = false;  ///< something of it lies outside the window or the near plane
  /// The clipped, projected front faces (pixels), for callers that draw them; a convex
  /// part wholly before the near plane as one polygon, the hull of its corners.
  std::vector<std::vector<dvec2>> polygons;
};
/// `convex`, if given, says per Environment object whether it is a closed convex solid
/// (closed_convex_parts); otherwise each part is tested.
Footprint footprint(const Environment& env, const std::vector<std::uint32_t>& parts,
                    const Camera& camera, const std::vector<char>* convex = nullptr);
/// Per Environment object: whether its faces bound a convex solid (every corner on or
/// behind every face's plane, within a micrometre, and its edges in pairs run opposite
/// ways); terrain and objects of more than 512 faces are not tested: 0.
std::vector<char> closed_convex_parts(const Environment& env);

struct ObjectTruth {
  std::uint32_t id = 0;
  bool has_mask = false;
  int bbox[4] = {0, 0, 0, 0};  ///< x, y, width, height (pixels)
  double visible_pixels = 0.0;
  std::uint64_t mask_pixels = 0;
  double unoccluded_pixels = 0.0;
  double visible_fraction = 0.0;
  bool truncated = false;
  double range = 0.0;
  double nearest_range = 0.0;
  double azimuth = 0.0, elevation = 0.0;  ///< degrees from the boresight
  bool below_threshold = false;
  std::vector<std::uint32_t> rle;  ///< COCO uncompressed RLE counts (column-major)
};

struct FrameTruth {
  /// Per element, the truth object id and the class id (0: nothing), as runs; their
  /// images are ids.object_image() and ids.category_image().
  IdRuns ids;
  std::vector<ObjectTruth> objects;  ///< objects in view, by id
};

/// COCO uncompressed RLE of the elements equal to `id`, column-major, starting with
/// the outside run (which may be 0).
std::vector<std::uint32_t> coco_rle(const Image<std::uint32_t>& image, std::uint32_t id);

/// Everything above for one frame. `coverage` from `part_coverage`; `depth` the scan
/// stage's distance image; `min_visible_pixels` the threshold for `below_threshold`.
FrameTruth frame_truth(const Environment& env, const TruthLegend& legend, const Camera& camera,
                       const FaceIdImage& face, const DepthImage& depth,
                       const std::vector<double>& coverage, double min_visible_pixels);

/// The camera as others consume it: intrinsics, world-from-camera 4×4 (ENU, camera
/// x right, y down, z forward), geodetic position and heading/pitch/roll.
nlohmann::json camera_truth_json(const FrameSpec& spec);

/// Each object's `segmentation` as the record holds it, `{"counts": rle, "size": [h, w]}`,
/// in the order of truth.objects.
std::vector<std::string> segmentation_texts(const FrameTruth& truth);

/// One frame's truth record (`truth/frame_NNNN.json`): frame, time, the files, the
/// camera and each object in view (with its segmentation).
nlohmann::json frame_truth_json(const FrameSpec& spec, const TruthLegend& legend,
                                const FrameTruth& truth, const std::string& image_file);

/// The same record with `file` (the display frame) added, as its dump() text, written
/// without building the tree; `segmentations` are segmentation_texts(truth), for a
/// caller that writes them elsewhere too.
std::string frame_truth_text(const FrameSpec& spec, const TruthLegend& legend,
                             const FrameTruth& truth, const std::string& image_file,
                             const std::string& display_file,
                             const std::vector<std::string>& segmentations);
inline std::string frame_truth_text(const FrameSpec& spec, const TruthLegend& legend,
                                    const FrameTruth& truth, const std::string& image_file,
                                    const std::string& display_file) {
  return frame_truth_text(spec, legend, truth, image_file, display_file, segmentation_texts(truth));
}

}  // namespace aeoss
