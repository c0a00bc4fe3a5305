#pragma once
/// Appends convex planar faces to an Environment, computing each face's plane and
/// outward normal (Newell's method), sharing corners that coincide exactly within one
/// object, and checking that it is planar and not degenerate.
///
/// A model that is not one convex solid is built as several convex parts
/// (`begin_part`): each part is an `Object` of its own, so that the priority stage can
/// order the parts of, say, a letter or a lattice tower exactly. The first part keeps
/// the scene object's name; later parts are named `name#2`, `name#3`, ...
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/environment.hpp"

namespace aeoss {

class SolidBuilder {
 public:
  /// Faces added go to a new object `name` (layer `layer`) of `env`; errors name
  /// `where` and `key`.
  SolidBuilder(Environment& env, std::string name, Layer layer, SourceLocation where,
               std::string key);
  /// Faces added go to the existing object `object` (its face range starts here).
  SolidBuilder(Environment& env, std::uint32_t object, SourceLocation where, std::string key);

  /// Adds one face from its corners, counter-clockwise seen from outside (ENU metres),
  /// with optional unit normals of the smooth surface at each corner (curvature).
  void add_face(const std::vector<dvec3>& corners, const FourTones& tones,
                const std::vector<dvec3>& corner_normals = {});

  /// Starts the next convex part: later faces go to a new object. A part with no faces
  /// yet is reused.
  void begin_part();

  /// Fills in every part's face range, centroid and bounds; returns the object indices.
  std::vector<std::uint32_t> finish();

  [[nodiscard]] const SourceLocation& where() const { return where_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  [[noreturn]] void fail(const std::string& what) const;
  /// Records a warning (something that still renders) about this object.
  void warn(const std::string& what);
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  /// Records what the compiler changed in what the user wrote (a split, say).
  void note(const std::string& what);
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }

  /// Largest distance a corner may lie off its face's plane, metres.
  static constexpr double planarity_tolerance = 1e-6;

 private:
  void open_object();
  Environment& env_;
  std::string name_;
  Layer layer_;
  SourceLocation where_;
  std::string key_;
  std::vector<std::uint32_t> parts_;
  std::vector<std::string> warnings_;
  std::vector<std::string> notes_;
  std::map<std::tuple<double, double, double>, std::uint32_t> shared_;  ///< corners of this part
};

/// Fills in an object's centroid (mean of its distinct vertices) and bounds from its
/// face range [first_face, first_face + face_count).
void finish_object(Environment& env, std::uint32_t object);

/// Fills in an object's centroid and bounds from its distinct vertices `corners`
/// (indices into `vertices`, ascending).
void bound_object(Object& object, const std::vector<dvec3>& vertices,
                  const std::vector<std::uint32_t>& corners);

}  // namespace aeoss
