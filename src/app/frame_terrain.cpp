#include "app/frame_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scene/terrain_levels.hpp"
#include "view/view.hpp"

namespace aeoss {

TerrainSelection select_terrain_blocks(const Environment& env, const Camera& camera) {
  if (!env.levels) return {};
  const TerrainLevels& l = *env.levels;
  const HeightField& f = env.terrain;
  // Two bounds on the elements a block's height error δ spans, each over every point of
  // the block and every direction of the frame; the block is split where the smaller is
  // over error_px.
  // - Any displacement δ at slant distance r moves a point by at most
  //   δ·K·(1 + sx² + sy²) / r elements (K elements per unit tangent, (sx, sy) the
  //   ray's tangents, at most the frame corner's): r is the block's nearest point.
  const double elements_per_radian =
      camera.width / (2.0 * camera.tan_half_h) *
      (1.0 + camera.tan_half_h * camera.tan_half_h + camera.tan_half_v * camera.tan_half_v);
  // - The error is vertical: moved by t along the up axis, a point at depth u (along the
  //   boresight) with tangents (sx, sy) moves on the screen by
  //   t / (u + t·up_u) · (K_h·(up_v − sx·up_u), K_v·(up_w − sy·up_u)), where up_u, up_v,
  //   up_w are the up axis in the sensor's axes. The vector's length is convex in
  //   (sx, sy), so its largest over the frame is at a corner. The frame is widened by
  //   error_px (at least an element) each side, for points just outside it that move
  //   in. u is at least the block's least depth (no nearer than the near plane, where
  //   nearer points are cut off), and u + t·up_u at least u − δ·|up_u|.
  const dvec3 up(0.0, 0.0, 1.0);
  const double up_u = glm::dot(up, camera.axes[0]), up_v = glm::dot(up, camera.axes[1]),
               up_w = glm::dot(up, camera.axes[2]);
  const double k_h = camera.width / (2.0 * camera.tan_half_h),
               k_v = camera.height / (2.0 * camera.tan_half_v);
  const double margin = 2.0 * std::max(1.0, l.error_px);
  const double sx_edge = camera.tan_half_h * (1.0 + margin / camera.width),
               sy_edge = camera.tan_half_v * (1.0 + margin / camera.height);
  double per_metre_at_depth = 0.0;  // the largest screen movement, elements per metre at depth 1
  for (const double sx : {-sx_edge, sx_edge})
    for (const double sy : {-sy_edge, sy_edge})
      per_metre_at_depth = std::max(per_metre_at_depth,
                                    std::hypot(k_h * (up_v - sx * up_u), k_v * (up_w - sy * up_u)));
  TerrainSelection out(static_cast<std::size_t>(l.tiles()));
  const double east_edge = f.west + (f.columns - 1) * f.spacing;
  const double north_edge = f.south + (f.rows - 1) * f.spacing;
  // Block (ci, cj) of 2^level cells in tile t, its box the block's extent and the tile's
  // heights: split where it is in view and its error is not allowed, then its quarters.
  auto visit = [&](auto& self, int t, int i0, int j0, int ci, int cj, int level) -> void {
    if (level == 0) return;
    const int s = 1 << level;
    const dvec3 lo(f.west + ci * f.spacing, f.south + cj * f.spacing,
                   l.low[static_cast<std::size_t>(t)]);
    const dvec3 hi(std::min(f.west + (ci + s) * f.spacing, east_edge),
                   std::min(f.south + (cj + s) * f.spacing, north_edge),
                   l.high[static_cast<std::size_t>(t)]);
    if (box_outside(camera, lo, hi)) return;
    const double distance =
        glm::length(glm::max(glm::max(lo - camera.position, camera.position - hi), dvec3(0.0)));
    // The least depth over the box: at a corner, as depth is linear.
    const dvec3 from = lo - camera.position, size = hi - lo;
    double depth = glm::dot(from, camera.axes[0]);
    for (int a = 0; a < 3; ++a) depth += std::min(0.0, size[a] * camera.axes[0][a]);
    depth = std::max(depth, camera.near);
    const int slot = terrain_block_slot(level, (ci - i0) >> level, (cj - j0) >> level);
    const double error = l.block_height_error(t, slot);
    if (error * elements_per_radian <= l.error_px * distance) return;
    const double moved = depth - error * std::abs(up_u);
    if (moved > 0.0 && error * per_metre_at_depth <= l.error_px * moved) return;
    out[static_cast<std::size_t>(t)].set(slot);
    const int half = s / 2;
    for (const auto& [di, dj] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}})
      self(self, t, i0, j0, ci + di * half, cj + dj * half, level - 1);
  };
  for (int t = 0; t < l.tiles(); ++t) {
    const int i0 = t % l.tiles_east * terrain_tile_cells,
              j0 = t / l.tiles_east * terrain_tile_cells;
    const int i1 = std::min(i0 + terrain_tile_cells, f.columns - 1),
              j1 = std::min(j0 + terrain_tile_cells, f.rows - 1);
    const int level = l.coarsest[static_cast<std::size_t>(t)];
    for (int cj = j0; cj < j1; cj += 1 << level)
      for (int ci = i0; ci < i1; ci += 1 << level) visit(visit, t, i0, j0, ci, cj, level);
  }
  return out;
}

const Environment& FrameEnvironment::at(const Camera& camera) {
  if (!base_.levels) return base_;
  TerrainSelection levels = select_terrain_blocks(base_, camera);
  if (!own_) {
    own_.emplace(base_);
    levels_ = uniform_selection(*base_.levels, base_.levels->coarsest);
  }
  if (levels != levels_) {
    replace_terrain_faces(*own_, levels);
    levels_ = std::move(levels);
    tones_.reset();
    caster_.reset();
  }
  return *own_;
}

ToneCache& FrameEnvironment::tones(ToneCache& shared) {
  if (!own_) return shared;
  if (!tones_) tones_ = std::make_unique<ToneCache>(*own_);
  return *tones_;
}

const RayCaster& FrameEnvironment::caster(const RayCaster& shared) {
  if (!own_) return shared;
  if (!caster_) caster_ = std::make_unique<RayCaster>(*own_, default_anchor(base_));
  return *caster_;
}

FrameEnvironments::Lease::~Lease() {
  const std::lock_guard lock(pool_.mutex_);
  pool_.free_.push_back(std::move(frame_));
}

FrameEnvironments::Lease FrameEnvironments::lease() {
  const std::lock_guard lock(mutex_);
  if (free_.empty()) return {*this, std::make_unique<FrameEnvironment>(base_)};
  std::unique_ptr<FrameEnvironment> frame = std::move(free_.back());
  free_.pop_back();
  return {*this, std::move(frame)};
}

}  // namespace aeoss
