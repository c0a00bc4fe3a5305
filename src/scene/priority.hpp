#pragma once
/// Priority information (the seed's PRIF): clusters and the tree of separating planes.
///
/// Every object is a cluster of its own. The tree is built over the clusters of the solid
/// layer: a node's plane has every cluster of its subtree wholly on one side (within
/// 1e-6 m), so that from any viewpoint the clusters on the viewer's side of the plane are
/// nearer in priority than those on the other side. Candidate planes, tried in this order:
/// an axis-aligned gap between the clusters' bounds (nearest the median), then the face
/// planes of the clusters (convex objects: a face plane has its own object behind it).
/// A set no candidate splits becomes a leaf; the view stage orders a leaf's clusters by
/// centroid distance. Within a leaf, pairs that no plane separates and whose bounds
/// overlap are the unseparated (interpenetrating) pairs.
#include <string>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

/// Fills `env.clusters` (one per object, with its corners), each object's `cluster`,
/// `env.priority` and `env.unseparated`.
void build_priority(Environment& env);

/// The cluster of one object alone (its name, layer, bounds and distinct corners).
Cluster object_cluster(const Environment& env, std::uint32_t object);

/// Orders distinct corners (ascending indices) as a cluster keeps them: lowest first, by
/// up, then by index.
void lowest_first(const Environment& env, std::vector<std::uint32_t>& corners);

/// Whether some plane (a face plane of either cluster, or an axis-aligned plane)
/// separates the two clusters' vertices.
bool separable(const Environment& env, std::uint32_t a, std::uint32_t b);

/// Pairs of decal objects (of different scene objects) whose upward faces overlap in plan
/// by more than a few centimetres: the layer order does not say which is on top.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_decals(const Environment& env);

/// The priority order (nearest first) of the tree's clusters from `eye`: at each node,
/// the subtree on the eye's side of the plane first; a leaf's clusters by distance from
/// `eye` to their centroids.
std::vector<std::uint32_t> priority_order(const Environment& env, const dvec3& eye);

}  // namespace aeoss
