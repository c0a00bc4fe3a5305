#pragma once
/// The straight skeleton of a polygon with holes, for hipped roofs over any footprint.
///
/// Every side of the polygon moves inward at unit speed, parallel to itself; the corners
/// follow the sides' intersections. Where a side shrinks to nothing its neighbours meet
/// (an edge event); where a reflex corner runs into another side the polygon splits in
/// two, or a hole's wavefront joins the outline's (a split event). The paths of the
/// corners are the skeleton. Each side sweeps one face: the points the moving side
/// reaches first, each at the time it reaches it. A roof of one pitch over the footprint
/// is that time times the slope, so each face is a plane through its side (Aichholzer,
/// Aurenhammer, Alberts and Gärtner, "A novel type of skeleton for polygons", J. UCS
/// 1(12), 1995).
///
/// The events are found one at a time, the earliest first, each by trying every corner
/// against every side: meant for building footprints, of tens of corners. On random
/// star-shaped outlines (Release, this project's 2-core box) it took 0.011 ms at 10
/// corners, 0.30 ms at 50 and 10.4 ms at 200.
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "core/math.hpp"

namespace aeoss {

struct SkeletonFace {
  std::size_t side = 0;    ///< the side's index over the outline's sides, then each hole's
  std::size_t before = 0;  ///< the side before it on its ring, and the one after
  std::size_t after = 0;
  dvec2 a, b;                 ///< the side, from corner a to corner b
  std::vector<dvec2> points;  ///< counter-clockwise, starting with a and b
};

struct StraightSkeleton {
  std::vector<SkeletonFace> faces;             ///< one per side, in side order (none for a gable)
  std::vector<std::pair<dvec2, dvec2>> sides;  ///< every ring's sides, in that order
  double reach = 0.0;  ///< the latest event's time: the largest depth inside
  double size = 0.0;   ///< the outline's `diagonal` (shapes.hpp), for tolerances
};

/// The skeleton of a simple polygon, counter-clockwise, with holes inside it, each
/// clockwise (their sides move into the polygon too), without repeated corners; nullopt
/// when it is not found consistently (the faces must tile the polygon: their areas add
/// up to its area less the holes').
std::optional<StraightSkeleton> straight_skeleton(
    const std::vector<dvec2>& polygon, const std::vector<std::vector<dvec2>>& holes = {});

/// Gables at the ends of wings, for a gabled roof: a side whose face is a triangle, between
/// two sides that run in opposite directions, becomes a gable. Its face is dropped, and
/// the triangle's apex (the ridge's end) moves along the ridge to the side's line, so that
/// the two faces beside it run out to the side. Returns how many sides became gables.
int make_gables(StraightSkeleton& skeleton);

/// The depth of a point inside face `face`: its distance from the face's side's line.
double skeleton_depth(const SkeletonFace& face, const dvec2& p);

}  // namespace aeoss
