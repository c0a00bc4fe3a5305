#pragma once
/// Convex building blocks shared by the model book's pages, all in an object's local
/// frame (x along the heading, y left, z up; metres) and wound outward.
#include <functional>
#include <string>
#include <vector>

#include "scene/model_book.hpp"
#include "scene/skeleton.hpp"

namespace aeoss {

/// The box [-length/2, length/2] x [-width/2, width/2] x [base, top]: its top face in
/// `top_tones`, its four sides and bottom in `side_tones`. Six faces.
void add_box(SolidBuilder& out, const Placement& place, double length, double width, double base,
             double top, const FourTones& top_tones, const FourTones& side_tones);

/// The axis-aligned local box [lo, hi]: top in `top_tones`, the rest in `side_tones`.
void add_block(SolidBuilder& out, const Placement& place, const dvec3& lo, const dvec3& hi,
               const FourTones& top_tones, const FourTones& side_tones);

/// A convex polygon (`outline`, 2D points in the plane spanned by `e1`, `e2` about
/// `origin`, either winding) extruded along e1 x e2 from `near` to `far`: the cap at
/// `far` in `cap_tones`, the other cap and the sides in `side_tones`. With `walled`, only
/// the sides a-b for which it is true have a face.
void add_extrusion(SolidBuilder& out, const Placement& place, const dvec3& origin, const dvec3& e1,
                   const dvec3& e2, std::vector<dvec2> outline, double near, double far,
                   const FourTones& cap_tones, const FourTones& side_tones,
                   const std::function<bool(const dvec2&, const dvec2&)>& walled = {});

/// A convex polygon in local (x, y) extruded upward from `base` to `top`.
void add_prism(SolidBuilder& out, const Placement& place, const std::vector<dvec2>& outline,
               double base, double top, const FourTones& top_tones, const FourTones& side_tones);

/// A pitched-roof building's `size = { length, width, eave, ridge }` (metres, each
/// positive, the ridge higher than the eave), read and finished.
struct RoofedSize {
  double length, width, eave, ridge;
};
RoofedSize read_roofed_size(const TomlTable& object);

/// A rectangular building length x width (local x along the length) under a gable roof
/// whose ridge runs along the length: walls from z = 0 to `eave`, ridge at `ridge` (>
/// eave). Seven faces, one convex solid (the page `gable_roof_building`).
void add_gable_building(SolidBuilder& out, const Placement& place, double length, double width,
                        double eave, double ridge, const FourTones& roof, const FourTones& walls);

/// The same under a hip roof with a ridge `ridge_length` long (0: a pyramid). Nine faces,
/// one convex solid (the page `hip_roof_building`).
void add_hip_building(SolidBuilder& out, const Placement& place, double length, double width,
                      double eave, double ridge, double ridge_length, const FourTones& roof,
                      const FourTones& walls);

/// Pitched roofs over a convex footprint that is not a rectangle (`add_convex_roof_building`).
///  - hipped: a roof face over every side;
///  - pyramidal: triangles from every side to one apex over the outline's centroid;
///  - gabled (four corners only): roof faces over the longer pair of opposite sides, and
///    the other two sides' walls rise to the roof as gables.
/// Every roof face has one slope. Over a point the roof (hipped, gabled) is `eave` + slope
/// × the point's distance to the nearest roofed side's line: the lower envelope of those
/// sides' planes, convex over a convex outline, whose faces meet along the outline's
/// straight skeleton (on a rectangle, `add_hip_building` with a ridge length − width long,
/// and `add_gable_building`).
enum class ConvexRoof { hipped, pyramidal, gabled };

/// Whether the roof fits the outline: always, but gabled only on four corners (after
/// dropping those on a straight line between their neighbours).
bool convex_roof_fits(std::vector<dvec2> outline, ConvexRoof kind);
/// The outline (local x, y, counter-clockwise; for gabled four corners) under such a
/// roof: walls from z = 0 to `eave`, the roof's top `rise` above the eave. One convex
/// solid; a corner on a straight line between its neighbours is dropped first.
void add_convex_roof_building(SolidBuilder& out, const Placement& place, std::vector<dvec2> outline,
                              ConvexRoof kind, double eave, double rise, const FourTones& roof,
                              const FourTones& walls);
/// The roof's rise per unit of slope: the largest distance from a point of the outline to
/// its nearest roofed side (hipped, gabled), or the centroid's distance to its nearest
/// side (pyramidal). A roof pitched at angle a rises tan(a) times this.
double convex_roof_reach(std::vector<dvec2> outline, ConvexRoof kind);

/// A polygon split into convex `pieces` (`convex_pieces` of the outline, or of the
/// outline joined to its holes) extruded upward from `base` to `top`, each piece a part
/// of its own (`begin_part` after each). A piece has walls only where its side lies on
/// one of `rings` (the outline and its holes): where pieces meet there is none, since
/// nothing sees it there (drawn, it would show through the anti-aliased edge elements of
/// the nearer piece).
void add_split_prism(SolidBuilder& out, const Placement& place,
                     const std::vector<std::vector<dvec2>>& rings,
                     const std::vector<std::vector<dvec2>>& pieces, double base, double top,
                     const FourTones& top_tones, const FourTones& side_tones);

/// A hipped roof over an outline (local x, y) from its straight skeleton (`skeleton`,
/// scene/skeleton.hpp): every face at the slope `rise` /
/// `skeleton.reach`, so the deepest point is `rise` above the eave. Each face is cut into
/// convex pieces, each a part of its own: its roof, its floor at z = 0 and, where it
/// meets the outline, its wall up to `eave` (the sides where pieces meet have no wall:
/// nothing sees them). Returns the parts added.
int add_skeleton_roof_building(SolidBuilder& out, const Placement& place,
                               const StraightSkeleton& skeleton, double eave, double rise,
                               const FourTones& roof, const FourTones& walls);

/// A road surface (decal) `width` wide along local (x, y) points (no two consecutive
/// ones equal), `lift` above the terrain, in pieces at most `step` long on a grid, mitred
/// at bends (the page `road`). Returns why it cannot, adding nothing: a bend sharper than
/// 120 degrees, or more than `max_road_pieces` pieces; empty when it added the road.
constexpr double max_road_pieces = 100000.0;
std::string add_road_strip(SolidBuilder& out, const Placement& place,
                           const std::vector<dvec2>& points, double width, double lift, double step,
                           const FourTones& surface);

/// One point of a surface of revolution's profile: `radius` from the axis at `along`
/// metres along it. `normal` (radial, axial) is the smooth surface's normal there; zero
/// means "use the facet's own slope" (a crease).
struct ProfilePoint {
  double radius = 0.0;
  double along = 0.0;
  dvec2 normal{0.0};
};

/// A convex surface of revolution: `facets` flat faces around `axis` (unit) from
/// `base`, between consecutive profile points (`along` increasing, radius 0 only at
/// the ends, where the surface closes on an apex; otherwise a flat cap closes it).
/// Band i (between points i and i+1) takes `band_tones[i]`; caps take `cap_tones`.
/// Side faces carry vertex normals (the curvature simulation). `phase` turns the facets
/// about the axis, radians from `across` (a unit vector perpendicular to `axis`).
void add_revolution(SolidBuilder& out, const Placement& place, const dvec3& base, const dvec3& axis,
                    const dvec3& across, const std::vector<ProfilePoint>& profile, int facets,
                    double phase, const std::vector<FourTones>& band_tones,
                    const FourTones& cap_tones);

/// Twice the signed area of a 2D polygon (positive: counter-clockwise).
double twice_signed_area(const std::vector<dvec2>& polygon);
/// The length of the diagonal of the points' bounding box: their size, for tolerances.
double diagonal(const std::vector<dvec2>& points);
/// Splits a simple polygon (either winding, no repeated corners) into convex pieces,
/// counter-clockwise: ear clipping, then Hertel–Mehlhorn merging of the triangles.
/// Returns an empty list when the polygon is not simple.
std::vector<std::vector<dvec2>> convex_pieces(std::vector<dvec2> polygon);

}  // namespace aeoss
