#pragma once
/// Appends convex planar faces to an Environment, computing each face's plane and
/// outward normal (Newell's method), sharing corners that coincide exactly within one
/// object, and checking that it is planar and not degenerate.
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

class SolidBuilder {
 public:
  /// Faces added go to `object` of `env`; errors name `where` and `key`.
  SolidBuilder(Environment& env, std::uint32_t object, SourceLocation where, std::string key);

  /// Adds one face from its corners, counter-clockwise seen from outside (ENU metres).
  void add_face(const std::vector<dvec3>& corners, const FourTones& tones);

  /// Largest distance a corner may lie off its face's plane, metres.
  static constexpr double planarity_tolerance = 1e-6;

 private:
  Environment& env_;
  std::uint32_t object_;
  SourceLocation where_;
  std::string key_;
  std::map<std::tuple<double, double, double>, std::uint32_t> shared_;  ///< corners seen so far
};

/// Fills in an object's face range, centroid (mean of its distinct vertices) and bounds.
void finish_object(Environment& env, std::uint32_t object);

}  // namespace aeoss
