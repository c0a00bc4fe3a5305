#pragma once
/// Frame 2: from the environment, its tones and a camera to clipped, projected
/// polygons in priority order (nearest first) — the seed's edge control words.
///
/// Per cluster: cull it whole if its bounds lie outside the view volume. Per object:
/// drop it if its projected size (bounding-sphere diameter in elements) is below
/// `ViewOptions::min_object_pixels` (terrain is never dropped). Per face: cull it if
/// its back is to the sensor; transform its corners into station point coordinates
/// (u boresight, v right, w up; double precision); clip against the near plane
/// u = near and the four window planes |v| <= u·tan_half_h, |w| <= u·tan_half_v
/// (Sutherland–Hodgman, before any division, so corners behind the sensor or with
/// infinite tangents never reach the projection; the cut edges are the seed's pseudo
/// edges; corner tones are interpolated along the cut edges); drop it if nothing is
/// left; project to pixel coordinates
///     x = (v/u / tan_half_h + 1) · width / 2,   y = (1 − w/u / tan_half_v) · height / 2
/// (pixel (0,0) top-left, centres at +0.5).
///
/// Priority: objects by layer (solids, then decals, then terrain), within a layer by
/// the environment's separating-plane tree over clusters (the side of each plane the
/// sensor is on decides which subtree comes first), then by distance from the sensor
/// to the cluster's centroid, then to the object's. A convex solid's front faces do
/// not overlap, so their order within an object is free.
///
/// Where the list cannot be trusted — two solid clusters no plane separates (same
/// leaf of the tree, or no tree) that overlap on screen and in depth, a pair the
/// compiler reported as interpenetrating, or a solid sunk into the terrain (the
/// terrain is higher than its base somewhere under it) and the terrain — the run of the list from
/// the first to the last of them becomes one `PriorityUnit` marked `by_depth`: the scan stage
/// resolves it by comparing depths along the spans.
#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "illuminate/illuminate.hpp"

namespace aeoss {

struct ScreenVertex {
  double x = 0.0;     ///< pixels, right
  double y = 0.0;     ///< pixels, down
  float tone = 0.0f;  ///< corner tone (equal to the face tone on flat faces)
};

/// A polygon's corners, in order: up to `inline_capacity` held in place (a triangle or a
/// quadrilateral needs no allocation), more on the heap.
class Corners {
 public:
  static constexpr std::size_t inline_capacity = 4;

  Corners() = default;
  Corners(std::initializer_list<ScreenVertex> list) { assign(list.begin(), list.size()); }
  Corners(const std::vector<ScreenVertex>& list) { assign(list.data(), list.size()); }
  Corners(const Corners& other) { assign(other.data(), other.size()); }
  Corners(Corners&& other) noexcept { take(other); }
  Corners& operator=(const Corners& other) {
    if (this != &other) assign(other.data(), other.size());
    return *this;
  }
  Corners& operator=(Corners&& other) noexcept {
    if (this != &other) take(other);
    return *this;
  }
  Corners& operator=(const std::vector<ScreenVertex>& list) {
    assign(list.data(), list.size());
    return *this;
  }
  ~Corners() = default;

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] const ScreenVertex* data() const {
    return size_ <= inline_capacity ? local_ : heap_.data();
  }
  [[nodiscard]] ScreenVertex* data() { return size_ <= inline_capacity ? local_ : heap_.data(); }
  [[nodiscard]] const ScreenVertex* begin() const { return data(); }
  [[nodiscard]] const ScreenVertex* end() const { return data() + size_; }
  [[nodiscard]] ScreenVertex* begin() { return data(); }
  [[nodiscard]] ScreenVertex* end() { return data() + size_; }
  [[nodiscard]] const ScreenVertex& operator[](std::size_t i) const { return data()[i]; }
  [[nodiscard]] ScreenVertex& operator[](std::size_t i) { return data()[i]; }
  [[nodiscard]] const ScreenVertex& front() const { return data()[0]; }
  [[nodiscard]] const ScreenVertex& back() const { return data()[size_ - 1]; }
  operator std::span<const ScreenVertex>() const { return {data(), size_}; }

  void clear() {
    heap_.clear();
    size_ = 0;
  }
  void push_back(const ScreenVertex& v) {
    if (size_ < inline_capacity) {
      local_[size_++] = v;
      return;
    }
    if (size_ == inline_capacity) heap_.assign(local_, local_ + inline_capacity);
    heap_.push_back(v);
    ++size_;
  }

 private:
  void assign(const ScreenVertex* first, std::size_t n) {
    heap_.clear();
    if (n <= inline_capacity)
      std::copy(first, first + n, local_);
    else
      heap_.assign(first, first + n);
    size_ = n;
  }
  void take(Corners& other) {
    size_ = other.size_;
    if (size_ <= inline_capacity) {
      heap_.clear();
      std::copy(other.local_, other.local_ + size_, local_);
    } else {
      heap_ = std::move(other.heap_);
    }
    other.clear();
  }

  ScreenVertex local_[inline_capacity];
  std::vector<ScreenVertex> heap_;  ///< every corner, when there are more than fit in place
  std::size_t size_ = 0;
};

struct ProjectedPolygon {
  Corners corners;  ///< convex, in order
  std::uint32_t face = 0;
  std::uint32_t object = 0;
  Layer layer = Layer::solid;
  float tone = 0.0f;    ///< the face tone
  bool smooth = false;  ///< corner tones differ: interpolate (curvature)
  /// The face's plane in station point coordinates: dot(normal, (u, v, w)) == offset.
  dvec3 normal{0.0};
  double offset = 0.0;
};

/// A run of the priority list that the scan stage draws as one unit.
struct PriorityUnit {
  std::uint32_t first = 0;  ///< first polygon
  std::uint32_t count = 0;
  bool by_depth = false;  ///< resolve its polygons by depth, not by list order
};

struct ViewStats {
  int faces = 0;                 ///< faces in the environment
  int kept = 0;                  ///< faces that reach the scan stage
  int culled_back = 0;           ///< back to the sensor
  int culled_outside = 0;        ///< nothing left after clipping to the view volume
  int culled_cluster = 0;        ///< faces of clusters wholly outside the view volume
  int dropped = 0;               ///< faces of objects below the projected-size threshold
  int depth_units = 0;           ///< priority units resolved by depth
  int culled_cluster_units = 0;  ///< clusters wholly outside the view volume
  int occluded = 0;        ///< faces of clusters wholly behind closed elements (not projected)
  int occluded_units = 0;  ///< clusters wholly behind closed elements
  int dropped_units = 0;   ///< objects below the projected-size threshold
};

struct View {
  std::vector<ProjectedPolygon> polygons;  ///< priority order, nearest first
  std::vector<PriorityUnit> units;         ///< covering `polygons` in order
  ViewStats stats;
};

struct ViewOptions {
  double min_object_pixels = 0.0;  ///< 0: keep every object
  bool resolve_depth = true;       ///< false: trust the priority list everywhere
  bool priority_tree = true;       ///< false: ignore the tree, order by centroid distance
};

/// Station point coordinates (u, v, w) of an ENU point.
dvec3 to_station(const Camera& camera, const dvec3& enu);
/// Pixel position of a station point coordinate with u > 0.
ScreenVertex project(const Camera& camera, const dvec3& station);

/// What Frame 2 asks of the elements already drawn, for occlusion culling.
class CoverageQuery {
 public:
  virtual ~CoverageQuery() = default;
  /// Whether every element of [x0, x1) × [y0, y1) is closed: no polygon drawn after
  /// now can add to it.
  [[nodiscard]] virtual bool closed(int x0, int y0, int x1, int y1) const = 0;
};

/// Frame 2 one step at a time, in priority order, so that the scan stage can draw each
/// step before the next is projected. The tree is walked front to back: a node whose
/// bounds lie outside the view volume is culled with its whole subtree (hierarchical
/// frustum culling), and so is one whose bounds project onto closed elements only
/// (occlusion culling; a box with a corner not in front of the sensor is never culled
/// so). Each step projects one leaf's clusters and appends their units.
class ViewBuilder {
 public:
  ViewBuilder(const Environment& env, const SceneTones& tones, const Camera& camera,
              const ViewOptions& options = {});
  ~ViewBuilder();
  ViewBuilder(const ViewBuilder&) = delete;
  ViewBuilder& operator=(const ViewBuilder&) = delete;
  /// Appends the next step's polygons and units to `view` (`coverage` null: nothing is
  /// hidden); false when nothing is left.
  bool next(View& view, const CoverageQuery* coverage);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True when the box [lo, hi] (ENU) lies wholly outside one plane of the view volume
/// (the near plane or a side of the field of view).
bool box_outside(const Camera& camera, const dvec3& lo, const dvec3& hi);

/// +1 where box_outside holds; −1 where every corner of the box lies inside every plane
/// of the view volume by a margin above the rounding of any point's test (1e-9 of the
/// largest corner's station coordinates, summed, plus 1 m and the near distance), so
/// that every point of the box is kept by the clip tests; 0 otherwise. A cluster so
/// found inside, or under a tree node so found, has its faces projected without a clip
/// test.
int box_test(const Camera& camera, const dvec3& lo, const dvec3& hi);

/// The whole priority list, without occlusion culling.
View build_view(const Environment& env, const SceneTones& tones, const Camera& camera,
                const ViewOptions& options = {});

/// Flat tones only (one per face): for callers without curvature.
View build_view(const Environment& env, const std::vector<float>& face_tones, const Camera& camera,
                const ViewOptions& options = {});

}  // namespace aeoss
