#pragma once
/// The straight skeleton of a simple polygon, for hipped roofs over any footprint.
///
/// Every side of the polygon moves inward at unit speed, parallel to itself; the corners
/// follow the sides' intersections. Where a side shrinks to nothing its neighbours meet
/// (an edge event); where a reflex corner runs into another side the polygon splits in
/// two (a split event). The paths of the corners are the skeleton. Each side sweeps one
/// face: the points the moving side reaches first, each at the time it reaches it. A roof
/// of one pitch over the footprint is that time times the slope, so each face is a plane
/// through its side (Aichholzer, Aurenhammer, Alberts and Gärtner, "A novel type of
/// skeleton for polygons", J. UCS 1(12), 1995).
///
/// The events are found one at a time, the earliest first, over every corner and side,
/// so the cost is cubic in the corners: meant for building footprints (tens of corners).
#include <cstddef>
#include <optional>
#include <vector>

#include "core/math.hpp"

namespace aeoss {

struct SkeletonFace {
  std::size_t side = 0;       ///< the polygon's side i, from corner i to corner i + 1
  std::vector<dvec2> points;  ///< counter-clockwise, starting with the side's two corners
};

struct StraightSkeleton {
  std::vector<SkeletonFace> faces;  ///< one per side, in side order
  double reach = 0.0;               ///< the latest event's time: the largest depth inside
};

/// The skeleton of a simple polygon, counter-clockwise, without repeated corners or
/// corners on a straight line between their neighbours; nullopt when it is not found
/// consistently (the faces must tile the polygon: their areas add up to its area).
std::optional<StraightSkeleton> straight_skeleton(const std::vector<dvec2>& polygon);

/// The depth of a point inside face `face` of the skeleton of `polygon`: its distance
/// from the face's side's line.
double skeleton_depth(const std::vector<dvec2>& polygon, const SkeletonFace& face, const dvec2& p);

}  // namespace aeoss
