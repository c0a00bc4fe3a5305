#pragma once
/// The terrain a frame is drawn from, when the scene's terrain has levels
/// (`[terrain] error_px`, scene/terrain_levels.hpp).
///
/// Each frame draws per tile the coarsest blocks whose height error δ, as a vertical
/// shift of any point of the block, moves it by at most `error_px` elements: from the
/// tile down, a block in view is split into its quarters where its error moves a point by
/// more. Of two bounds on that movement the smaller decides (frame_terrain.cpp derives
/// both):
/// - δ·K·(1 + tan²(h/2) + tan²(v/2)) / r, with r the distance to the block's nearest point
///   and K = width / (2 tan(h/2)): any shift, in the frame's worst direction;
/// - δ·G / (u − δ·|up_u|), with u the block's least depth along the boresight (at least
///   the near distance) and G the largest length, over the frame's corners, of the
///   screen movement per metre of height at unit depth.
/// A block's box is its extent with its tile's heights. A block wholly outside the field
/// of view is not split. Everything downstream (Frames 2 and 3, the tape, the ground
/// truth, the ray-casting cross-check) sees the same per-frame terrain.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/raycast.hpp"
#include "scene/terrain_levels.hpp"

namespace aeoss {

/// Per tile of `env.levels`, the blocks this camera asks for (empty without levels).
TerrainSelection select_terrain_blocks(const Environment& env, const Camera& camera);

/// The environment of one frame at a time: the compiled scene itself without levels,
/// else a copy whose terrain follows the camera (rebuilt only when the selection
/// changes). Not thread-safe; see `FrameEnvironments`.
class FrameEnvironment {
 public:
  explicit FrameEnvironment(const Environment& base) : base_(base) {}
  const Environment& at(const Camera& camera);
  /// The blocks drawn in the environment `at` last returned (empty without levels).
  [[nodiscard]] const TerrainSelection& levels() const { return levels_; }
  /// A tone cache for the environment `at` last returned: `shared` without levels.
  ToneCache& tones(ToneCache& shared);
  /// Embree's scene of the environment `at` last returned (built once per terrain,
  /// anchored as `shared`'s): `shared` without levels.
  const RayCaster& caster(const RayCaster& shared);

 private:
  const Environment& base_;
  std::optional<Environment> own_;
  TerrainSelection levels_;
  std::unique_ptr<ToneCache> tones_;
  std::unique_ptr<RayCaster> caster_;
};

/// Frame environments for concurrent frames: each `lease` takes one no other thread
/// holds (making one if needed) until the lease ends.
class FrameEnvironments {
 public:
  explicit FrameEnvironments(const Environment& base) : base_(base) {}
  class Lease {
   public:
    Lease(FrameEnvironments& pool, std::unique_ptr<FrameEnvironment> frame)
        : pool_(pool), frame_(std::move(frame)) {}
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    ~Lease();
    FrameEnvironment& operator*() const { return *frame_; }
    FrameEnvironment* operator->() const { return frame_.get(); }

   private:
    FrameEnvironments& pool_;
    std::unique_ptr<FrameEnvironment> frame_;
  };
  Lease lease();

 private:
  const Environment& base_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<FrameEnvironment>> free_;
};

}  // namespace aeoss
