#include "app/frame_terrain.hpp"

#include <algorithm>
#include <stdexcept>

#include "scene/terrain_levels.hpp"
#include "view/view.hpp"

namespace aeoss {

std::vector<std::uint8_t> select_tile_levels(const Environment& env, const Camera& camera) {
  if (!env.levels) return {};
  const TerrainLevels& l = *env.levels;
  const HeightField& f = env.terrain;
  const double elements_per_radian =
      camera.width / (2.0 * camera.tan_half_h) *
      (1.0 + camera.tan_half_h * camera.tan_half_h + camera.tan_half_v * camera.tan_half_v);
  std::vector<std::uint8_t> out(l.coarsest);
  const double tile = f.spacing * terrain_tile_cells;
  const double east_edge = f.west + (f.columns - 1) * f.spacing;
  const double north_edge = f.south + (f.rows - 1) * f.spacing;
  for (int t = 0; t < l.tiles(); ++t) {
    const int ti = t % l.tiles_east, tj = t / l.tiles_east;
    const dvec3 lo(f.west + ti * tile, f.south + tj * tile, l.low[static_cast<std::size_t>(t)]);
    const dvec3 hi(std::min(f.west + (ti + 1) * tile, east_edge),
                   std::min(f.south + (tj + 1) * tile, north_edge),
                   l.high[static_cast<std::size_t>(t)]);
    if (box_outside(camera, lo, hi)) continue;
    const double distance =
        glm::length(glm::max(glm::max(lo - camera.position, camera.position - hi), dvec3(0.0)));
    int level = l.coarsest[static_cast<std::size_t>(t)];
    while (level > 0 && !(l.tile_error(t, level) * elements_per_radian <= l.error_px * distance))
      --level;
    out[static_cast<std::size_t>(t)] = static_cast<std::uint8_t>(level);
  }
  return out;
}

const Environment& FrameEnvironment::at(const Camera& camera) {
  if (!base_.levels) return base_;
  std::vector<std::uint8_t> levels = select_tile_levels(base_, camera);
  if (!own_) {
    own_.emplace(base_);
    levels_ = base_.levels->coarsest;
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
