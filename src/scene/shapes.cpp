#include "scene/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace aeoss {

void add_box(SolidBuilder& out, const Placement& place, double length, double width, double base,
             double top, const FourTones& top_tones, const FourTones& side_tones) {
  const double x = length / 2, y = width / 2;
  auto p = [&](double lx, double ly, double lz) { return place.to_enu({lx, ly, lz}); };
  // Local x forward, y left, z up is right-handed, so these windings face outward.
  out.add_face({p(-x, -y, top), p(x, -y, top), p(x, y, top), p(-x, y, top)}, top_tones);
  out.add_face({p(-x, -y, base), p(-x, y, base), p(x, y, base), p(x, -y, base)}, side_tones);
  out.add_face({p(x, -y, base), p(x, y, base), p(x, y, top), p(x, -y, top)}, side_tones);
  out.add_face({p(-x, y, base), p(-x, -y, base), p(-x, -y, top), p(-x, y, top)}, side_tones);
  out.add_face({p(-x, -y, base), p(x, -y, base), p(x, -y, top), p(-x, -y, top)}, side_tones);
  out.add_face({p(x, y, base), p(-x, y, base), p(-x, y, top), p(x, y, top)}, side_tones);
}

void add_block(SolidBuilder& out, const Placement& place, const dvec3& lo, const dvec3& hi,
               const FourTones& top_tones, const FourTones& side_tones) {
  add_prism(out, place, {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}, lo.z, hi.z,
            top_tones, side_tones);
}

double twice_signed_area(const std::vector<dvec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec2& u = p[i];
    const dvec2& v = p[(i + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return a;
}

double diagonal(const std::vector<dvec2>& points) {
  dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const dvec2& q : points) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  return points.empty() ? 0.0 : glm::length(hi - lo);
}

void add_extrusion(SolidBuilder& out, const Placement& place, const dvec3& origin, const dvec3& e1,
                   const dvec3& e2, std::vector<dvec2> outline, double near, double far,
                   const FourTones& cap_tones, const FourTones& side_tones,
                   const std::function<bool(const dvec2&, const dvec2&)>& walled) {
  if (twice_signed_area(outline) < 0.0) std::reverse(outline.begin(), outline.end());
  const dvec3 e3 = glm::cross(e1, e2);
  auto p = [&](const dvec2& q, double d) {
    return place.to_enu(origin + q.x * e1 + q.y * e2 + d * e3);
  };
  const std::size_t n = outline.size();
  std::vector<dvec3> cap;
  for (const dvec2& q : outline) cap.push_back(p(q, far));
  out.add_face(cap, cap_tones);
  cap.clear();
  for (std::size_t i = n; i-- > 0;) cap.push_back(p(outline[i], near));
  out.add_face(cap, side_tones);
  for (std::size_t i = 0; i < n; ++i) {
    const dvec2& a = outline[i];
    const dvec2& b = outline[(i + 1) % n];
    if (!walled || walled(a, b))
      out.add_face({p(a, near), p(b, near), p(b, far), p(a, far)}, side_tones);
  }
}

void add_prism(SolidBuilder& out, const Placement& place, const std::vector<dvec2>& outline,
               double base, double top, const FourTones& top_tones, const FourTones& side_tones) {
  add_extrusion(out, place, dvec3(0.0), {1, 0, 0}, {0, 1, 0}, outline, base, top, top_tones,
                side_tones);
}

namespace {

/// Whether segment a-b lies along one of `sides`, within `tolerance`.
bool along_sides(const std::vector<std::pair<dvec2, dvec2>>& sides, const dvec2& a, const dvec2& b,
                 double tolerance) {
  for (const std::pair<dvec2, dvec2>& side : sides) {
    // (Named copies: clang 14 cannot capture structured bindings in the lambda below.)
    const dvec2 c = side.first, d = side.second;
    const double length = glm::length(d - c);
    const dvec2 e = (d - c) / length;
    auto along = [&](const dvec2& q) {
      const dvec2 r = q - c;
      const double t = glm::dot(r, e);
      return std::abs(e.x * r.y - e.y * r.x) <= tolerance && t >= -tolerance &&
             t <= length + tolerance;
    };
    if (along(a) && along(b)) return true;
  }
  return false;
}

}  // namespace

void add_split_prism(SolidBuilder& out, const Placement& place,
                     const std::vector<std::vector<dvec2>>& rings,
                     const std::vector<std::vector<dvec2>>& pieces, double base, double top,
                     const FourTones& top_tones, const FourTones& side_tones) {
  const double tolerance = 1e-9 * diagonal(rings.front());  // the holes lie inside
  std::vector<std::pair<dvec2, dvec2>> sides;
  for (const std::vector<dvec2>& ring : rings)
    for (std::size_t i = 0; i < ring.size(); ++i)
      sides.emplace_back(ring[i], ring[(i + 1) % ring.size()]);
  auto on_rings = [&](const dvec2& a, const dvec2& b) {
    return along_sides(sides, a, b, tolerance);
  };
  for (const std::vector<dvec2>& piece : pieces) {
    add_extrusion(out, place, dvec3(0.0), {1, 0, 0}, {0, 1, 0}, piece, base, top, top_tones,
                  side_tones, on_rings);
    out.begin_part();
  }
}

void add_revolution(SolidBuilder& out, const Placement& place, const dvec3& base, const dvec3& axis,
                    const dvec3& across, const std::vector<ProfilePoint>& profile, int facets,
                    double phase, const std::vector<FourTones>& band_tones,
                    const FourTones& cap_tones) {
  const dvec3 a = across, b = glm::cross(axis, across);
  const std::size_t n = static_cast<std::size_t>(facets);
  auto radial = [&](std::size_t j) {
    const double t = phase + 2.0 * pi * static_cast<double>(j % n) / static_cast<double>(n);
    return std::cos(t) * a + std::sin(t) * b;
  };
  auto point = [&](const ProfilePoint& q, std::size_t j) {
    return place.to_enu(base + q.along * axis + q.radius * radial(j));
  };
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    const ProfilePoint& p0 = profile[i];
    const ProfilePoint& p1 = profile[i + 1];
    // The facet's own normal in (radial, axial): perpendicular to the profile segment.
    const dvec2 own = glm::normalize(dvec2(p1.along - p0.along, -(p1.radius - p0.radius)));
    const dvec2 n0 = glm::length(p0.normal) > 0 ? glm::normalize(p0.normal) : own;
    const dvec2 n1 = glm::length(p1.normal) > 0 ? glm::normalize(p1.normal) : own;
    auto smooth = [&](const dvec2& m, std::size_t j) {
      return place.direction(m.x * radial(j) + m.y * axis);
    };
    for (std::size_t j = 0; j < n; ++j) {
      if (p1.radius == 0.0) {
        out.add_face({point(p0, j), point(p0, j + 1), point(p1, j)}, band_tones[i],
                     {smooth(n0, j), smooth(n0, j + 1), smooth(n1, j) + smooth(n1, j + 1)});
      } else if (p0.radius == 0.0) {
        out.add_face({point(p0, j), point(p1, j + 1), point(p1, j)}, band_tones[i],
                     {smooth(n0, j) + smooth(n0, j + 1), smooth(n1, j + 1), smooth(n1, j)});
      } else {
        out.add_face({point(p0, j), point(p0, j + 1), point(p1, j + 1), point(p1, j)},
                     band_tones[i],
                     {smooth(n0, j), smooth(n0, j + 1), smooth(n1, j + 1), smooth(n1, j)});
      }
    }
  }
  if (profile.front().radius > 0.0) {
    std::vector<dvec3> cap;
    for (std::size_t j = n; j-- > 0;) cap.push_back(point(profile.front(), j));
    out.add_face(cap, cap_tones);
  }
  if (profile.back().radius > 0.0) {
    std::vector<dvec3> cap;
    for (std::size_t j = 0; j < n; ++j) cap.push_back(point(profile.back(), j));
    out.add_face(cap, cap_tones);
  }
}

RoofedSize read_roofed_size(const TomlTable& object) {
  const TomlTable size = object.table("size");
  RoofedSize r{};
  r.length = size.number("length", positive);
  r.width = size.number("width", positive);
  r.eave = size.number("eave", positive);
  r.ridge = size.number("ridge", positive);
  if (r.ridge <= r.eave) size.fail("ridge", "must be higher than eave");
  size.finish();
  return r;
}

void add_gable_building(SolidBuilder& out, const Placement& place, double length, double width,
                        double eave, double ridge, const FourTones& roof, const FourTones& walls) {
  const double x = length / 2, y = width / 2;
  auto p = [&](double lx, double ly, double lz) { return place.to_enu({lx, ly, lz}); };
  out.add_face({p(-x, -y, 0), p(-x, y, 0), p(x, y, 0), p(x, -y, 0)}, walls);
  out.add_face({p(-x, -y, 0), p(x, -y, 0), p(x, -y, eave), p(-x, -y, eave)}, walls);
  out.add_face({p(x, y, 0), p(-x, y, 0), p(-x, y, eave), p(x, y, eave)}, walls);
  out.add_face({p(x, -y, 0), p(x, y, 0), p(x, y, eave), p(x, 0, ridge), p(x, -y, eave)}, walls);
  out.add_face({p(-x, y, 0), p(-x, -y, 0), p(-x, -y, eave), p(-x, 0, ridge), p(-x, y, eave)},
               walls);
  out.add_face({p(-x, -y, eave), p(x, -y, eave), p(x, 0, ridge), p(-x, 0, ridge)}, roof);
  out.add_face({p(x, y, eave), p(-x, y, eave), p(-x, 0, ridge), p(x, 0, ridge)}, roof);
}

void add_hip_building(SolidBuilder& out, const Placement& place, double length, double width,
                      double eave, double ridge, double ridge_length, const FourTones& roof,
                      const FourTones& walls) {
  const double x = length / 2, y = width / 2, r = ridge_length / 2;
  auto p = [&](double lx, double ly, double lz) { return place.to_enu({lx, ly, lz}); };
  out.add_face({p(-x, -y, 0), p(-x, y, 0), p(x, y, 0), p(x, -y, 0)}, walls);
  out.add_face({p(-x, -y, 0), p(x, -y, 0), p(x, -y, eave), p(-x, -y, eave)}, walls);
  out.add_face({p(x, y, 0), p(-x, y, 0), p(-x, y, eave), p(x, y, eave)}, walls);
  out.add_face({p(x, -y, 0), p(x, y, 0), p(x, y, eave), p(x, -y, eave)}, walls);
  out.add_face({p(-x, y, 0), p(-x, -y, 0), p(-x, -y, eave), p(-x, y, eave)}, walls);
  if (r > 0.0) {
    out.add_face({p(-x, -y, eave), p(x, -y, eave), p(r, 0, ridge), p(-r, 0, ridge)}, roof);
    out.add_face({p(x, y, eave), p(-x, y, eave), p(-r, 0, ridge), p(r, 0, ridge)}, roof);
  } else {
    out.add_face({p(-x, -y, eave), p(x, -y, eave), p(0, 0, ridge)}, roof);
    out.add_face({p(x, y, eave), p(-x, y, eave), p(0, 0, ridge)}, roof);
  }
  out.add_face({p(x, -y, eave), p(x, y, eave), p(r, 0, ridge)}, roof);
  out.add_face({p(-x, y, eave), p(-x, -y, eave), p(-r, 0, ridge)}, roof);
}

namespace {

/// An outline without corners on a straight line between their neighbours (nor the tips
/// of spikes of no width).
std::vector<dvec2> strict_corners(std::vector<dvec2> outline) {
  for (bool dropped = true; dropped && outline.size() > 3;) {
    dropped = false;
    for (std::size_t i = 0; i < outline.size() && outline.size() > 3; ++i) {
      const dvec2 a = outline[(i + outline.size() - 1) % outline.size()], b = outline[i],
                  c = outline[(i + 1) % outline.size()];
      const dvec2 u = b - a, v = c - b;
      if (std::abs(u.x * v.y - u.y * v.x) <= 1e-9 * glm::length(u) * glm::length(v)) {
        outline.erase(outline.begin() + static_cast<std::ptrdiff_t>(i));
        dropped = true;
      }
    }
  }
  return outline;
}

/// Each side's unit inward normal (counter-clockwise outline): d_k(p) = n_k · (p − corner
/// k) is p's distance inward from side k's line.
std::vector<dvec2> inward_normals(const std::vector<dvec2>& outline) {
  std::vector<dvec2> normal;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const dvec2 d = glm::normalize(outline[(i + 1) % outline.size()] - outline[i]);
    normal.emplace_back(-d.y, d.x);
  }
  return normal;
}

/// The distance from p to the nearest roofed side's line.
double nearest_side(const std::vector<dvec2>& outline, const std::vector<dvec2>& normal,
                    const std::vector<char>& roofed, const dvec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < outline.size(); ++k)
    if (roofed[k]) d = std::min(d, glm::dot(normal[k], p - outline[k]));
  return d;
}

/// The roof's faces over a convex outline (counter-clockwise, strict corners), one per
/// roofed side: face i is where side i's line is the nearest of the roofed sides', the
/// outline cut by the half planes d_i <= d_j. Its corners keep the outline's own where
/// they survive. `reach`: the largest d over the faces' corners.
std::vector<std::vector<dvec2>> roof_faces(const std::vector<dvec2>& outline,
                                           const std::vector<dvec2>& normal,
                                           const std::vector<char>& roofed, double& reach) {
  auto distance = [&](std::size_t k, const dvec2& p) {
    return glm::dot(normal[k], p - outline[k]);
  };
  std::vector<std::vector<dvec2>> faces;
  reach = 0.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    if (!roofed[i]) continue;
    std::vector<dvec2> face = outline;
    for (std::size_t j = 0; j < outline.size() && face.size() >= 3; ++j)
      if (j != i && roofed[j])
        face =
            clip_half_space(face, [&](const dvec2& p) { return distance(j, p) - distance(i, p); });
    for (const dvec2& p : face) reach = std::max(reach, distance(i, p));
    faces.push_back(std::move(face));
  }
  return faces;
}

dvec2 centroid_of(const std::vector<dvec2>& outline) {
  dvec2 c(0.0);
  double a2 = 0.0;
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const dvec2 p = outline[i] - outline[0], q = outline[(i + 1) % outline.size()] - outline[0];
    const double w = p.x * q.y - p.y * q.x;
    c += (p + q) * w;
    a2 += w;
  }
  return outline[0] + c / (3.0 * a2);
}

/// Which sides carry the roof: every side, or (gabled) the longer pair of opposite ones.
std::vector<char> roofed_sides(const std::vector<dvec2>& outline, ConvexRoof kind) {
  std::vector<char> roofed(outline.size(), 1);
  if (kind == ConvexRoof::gabled) {
    if (outline.size() != 4)
      throw std::logic_error("add_convex_roof_building: a gabled outline needs four corners");
    auto side = [&](std::size_t i) { return glm::length(outline[(i + 1) % 4] - outline[i]); };
    const std::size_t first = side(0) + side(2) >= side(1) + side(3) ? 0 : 1;
    roofed = {0, 0, 0, 0};
    roofed[first] = roofed[first + 2] = 1;
  }
  return roofed;
}

}  // namespace

bool convex_roof_fits(std::vector<dvec2> outline, ConvexRoof kind) {
  return kind != ConvexRoof::gabled || strict_corners(std::move(outline)).size() == 4;
}

double convex_roof_reach(std::vector<dvec2> outline, ConvexRoof kind) {
  outline = strict_corners(std::move(outline));
  const std::vector<dvec2> normal = inward_normals(outline);
  if (kind == ConvexRoof::pyramidal)
    return nearest_side(outline, normal, std::vector<char>(outline.size(), 1),
                        centroid_of(outline));
  double reach = 0.0;
  roof_faces(outline, normal, roofed_sides(outline, kind), reach);
  return reach;
}

void add_convex_roof_building(SolidBuilder& out, const Placement& place, std::vector<dvec2> outline,
                              ConvexRoof kind, double eave, double rise, const FourTones& roof,
                              const FourTones& walls) {
  outline = strict_corners(std::move(outline));
  const std::size_t n = outline.size();
  auto p = [&](const dvec2& q, double z) { return place.to_enu({q.x, q.y, z}); };
  std::vector<dvec3> floor;
  for (std::size_t i = n; i-- > 0;) floor.push_back(p(outline[i], 0.0));
  out.add_face(floor, walls);
  // The roof's corners, the outline's first, at the eave: each ends a roofed side (d = 0
  // there, but for rounding). A pyramid has no others.
  std::vector<dvec2> corners(outline);
  std::vector<double> height(n, eave);
  std::vector<std::vector<std::size_t>> rings;
  if (kind != ConvexRoof::pyramidal) {
    const std::vector<dvec2> normal = inward_normals(outline);
    const std::vector<char> roofed = roofed_sides(outline, kind);
    double reach = 0.0;
    const std::vector<std::vector<dvec2>> faces = roof_faces(outline, normal, roofed, reach);
    const double slope = rise / reach;
    // Corners met by several faces are computed once per face: within rounding they are
    // one point, taken as the first met, so that the faces share them exactly; the
    // height is the lower envelope's there.
    auto corner = [&](const dvec2& q) {
      for (std::size_t k = 0; k < corners.size(); ++k)
        if (glm::length(corners[k] - q) <= 1e-7) return k;
      corners.push_back(q);
      height.push_back(eave + slope * std::max(0.0, nearest_side(outline, normal, roofed, q)));
      return corners.size() - 1;
    };
    for (const std::vector<dvec2>& face : faces) {
      std::vector<std::size_t> ring;
      for (const dvec2& q : face) {
        const std::size_t k = corner(q);
        if (ring.empty() || ring.back() != k) ring.push_back(k);
      }
      while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
      std::vector<dvec2> flat;
      for (std::size_t k : ring) flat.push_back(corners[k]);
      // A side whose face shrank to a point or a line has none.
      if (ring.size() >= 3 && std::abs(twice_signed_area(flat)) > 1e-9) rings.push_back(ring);
    }
  }
  // Walls: under a roofed side to the eave; a gable up to the roof, through every roof
  // corner on its side, from its second corner back to its first.
  for (std::size_t i = 0; i < n; ++i) {
    const dvec2 a = outline[i], b = outline[(i + 1) % n];
    std::vector<dvec3> wall = {p(a, 0.0), p(b, 0.0)};
    std::vector<std::pair<double, std::size_t>> top;  // (along the side from b, corner)
    const double length = glm::length(b - a);
    const dvec2 e = (b - a) / length;
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const dvec2 d = corners[k] - a;
      const double t = glm::dot(d, e);
      if (std::abs(e.x * d.y - e.y * d.x) <= 1e-7 && t >= -1e-7 && t <= length + 1e-7)
        top.emplace_back(length - t, k);
    }
    std::sort(top.begin(), top.end());
    for (const auto& [along, k] : top) wall.push_back(p(corners[k], height[k]));
    out.add_face(wall, walls);
  }
  if (kind == ConvexRoof::pyramidal) {
    const dvec3 apex = p(centroid_of(outline), eave + rise);
    for (std::size_t i = 0; i < n; ++i)
      out.add_face({p(outline[i], eave), p(outline[(i + 1) % n], eave), apex}, roof);
  }
  for (const std::vector<std::size_t>& ring : rings) {
    std::vector<dvec3> lifted;
    for (std::size_t k : ring) lifted.push_back(p(corners[k], height[k]));
    out.add_face(lifted, roof);
  }
}

int add_skeleton_roof_building(SolidBuilder& out, const Placement& place,
                               const StraightSkeleton& skeleton, double eave, double rise,
                               const FourTones& roof, const FourTones& walls) {
  const double slope = skeleton.reach > 0.0 ? rise / skeleton.reach : 0.0;
  auto p = [&](const dvec2& q, double z) { return place.to_enu({q.x, q.y, z}); };
  // A piece narrower than 1e-4 of the outline's size (2 mm across a 20 m house) is left
  // out: its plane would be found from points all but on one line.
  const double sliver = 1e-4 * skeleton.size;
  const double on_side = 1e-9 * skeleton.size;  // a piece's side along the outline
  int parts = 0;
  for (const SkeletonFace& face : skeleton.faces) {
    if (face.points.size() < 3) continue;
    // Corners on a straight line between their neighbours (several events along one
    // ridge) are dropped before the face is cut; a sliver of a face is left out.
    const std::vector<dvec2> corners = strict_corners(face.points);
    if (corners.size() < 3 || twice_signed_area(corners) <= 1e-9) continue;
    auto height = [&](const dvec2& q) {
      return eave + slope * std::max(0.0, skeleton_depth(face, q));
    };
    for (const std::vector<dvec2>& piece : convex_pieces(corners)) {
      double longest = 0.0;
      for (std::size_t i = 0; i < piece.size(); ++i)
        longest = std::max(longest, glm::length(piece[(i + 1) % piece.size()] - piece[i]));
      if (twice_signed_area(piece) <= 2.0 * sliver * longest) continue;
      if (parts > 0) out.begin_part();
      ++parts;
      const std::size_t n = piece.size();
      std::vector<dvec3> floor, top;
      for (std::size_t i = n; i-- > 0;) floor.push_back(p(piece[i], 0.0));
      for (const dvec2& q : piece) top.push_back(p(q, height(q)));
      out.add_face(floor, walls);
      // Walls on the outline only, up to the roof (the eave, or a gable's slope): a
      // piece's other sides stand against its neighbours, under their shared roof edge,
      // where nothing can see them. (Drawn, they showed through the anti-aliased edge
      // elements of the nearer piece in front until the scan gave each sample to the
      // nearer of two faces that change places inside an element: tests/cases/
      // hipped-footprints' tone RMSE was 1.151 with them against 0.484 without, and is
      // 0.483 with them since.)
      for (std::size_t i = 0; i < n; ++i) {
        const dvec2 a = piece[i], b = piece[(i + 1) % n];
        if (!along_sides(skeleton.sides, a, b, on_side)) continue;
        out.add_face({p(a, 0.0), p(b, 0.0), p(b, height(b)), p(a, height(a))}, walls);
      }
      out.add_face(top, roof);
    }
  }
  return parts;
}

std::string add_road_strip(SolidBuilder& out, const Placement& place, const std::vector<dvec2>& p,
                           double width, double lift, double step, const FourTones& surface) {
  // Left offsets at every point: mitred at bends, at most twice the half width.
  std::vector<dvec2> left(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const dvec2 in =
        glm::normalize(p[std::max<std::size_t>(i, 1)] - p[std::max<std::size_t>(i, 1) - 1]);
    const dvec2 on =
        glm::normalize(p[std::min(i + 1, p.size() - 1)] - p[std::min(i + 1, p.size() - 1) - 1]);
    const dvec2 nin(-in.y, in.x), non(-on.y, on.x);
    dvec2 m = glm::normalize(nin + non);
    const double c = glm::dot(m, non);
    if (!(c >= 0.5)) return "a bend is sharper than 120 degrees";
    left[i] = m * (width / 2 / c);
  }
  const bool grid = place.terrain && !place.terrain->empty();
  // Counted in floating point before anything is added: a far point would otherwise ask
  // for billions of pieces (and overflow the integer count).
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    total += grid ? std::max(1.0, std::ceil(glm::length(p[i + 1] - p[i]) / step)) : 1.0;
  if (!(total <= max_road_pieces)) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "the road needs %.0f pieces of at most %g m on the terrain grid: at most %.0f",
                  total, step, max_road_pieces);
    return why;
  }
  auto corner = [&](const dvec2& q) {
    dvec3 e = place.to_enu({q.x, q.y, 0.0});
    e.z = place.ground(e) + lift;
    return e;
  };
  // On a terrain grid the road is cut into parts of a few pieces each, so that each part
  // lies on few terrain tiles and is ordered among them.
  constexpr int pieces_per_part = 8;
  int in_part = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double length = glm::length(p[i + 1] - p[i]);
    const int pieces =
        grid ? std::max(1, static_cast<int>(std::ceil(length / step))) : 1;  // <= 1e5
    for (int k = 0; k < pieces; ++k) {
      if (grid && in_part++ == pieces_per_part) out.begin_part(), in_part = 1;
      const double t0 = static_cast<double>(k) / pieces, t1 = static_cast<double>(k + 1) / pieces;
      auto at = [&](double t, double side) {
        const dvec2 centre = p[i] + t * (p[i + 1] - p[i]);
        const dvec2 off = (1 - t) * left[i] + t * left[i + 1];
        return corner(centre + side * off);
      };
      const dvec3 r0 = at(t0, -1), r1 = at(t1, -1), l1 = at(t1, 1), l0 = at(t0, 1);
      const dvec3 n = glm::cross(r1 - r0, l0 - r0);
      if (std::abs(glm::dot(glm::normalize(n), l1 - r0)) < 1e-7) {
        out.add_face({r0, r1, l1, l0}, surface);
      } else {
        out.add_face({r0, r1, l1}, surface);
        out.add_face({r0, l1, l0}, surface);
      }
    }
  }
  return {};
}

namespace {

double cross(const dvec2& o, const dvec2& a, const dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool inside_triangle(const dvec2& p, const dvec2& a, const dvec2& b, const dvec2& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

bool segments_cross(const dvec2& a, const dvec2& b, const dvec2& c, const dvec2& d) {
  const double d1 = cross(a, b, c), d2 = cross(a, b, d), d3 = cross(c, d, a), d4 = cross(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool is_convex(const std::vector<dvec2>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (cross(p[i], p[(i + 1) % p.size()], p[(i + 2) % p.size()]) < -1e-12) return false;
  return true;
}

}  // namespace

std::vector<std::vector<dvec2>> convex_pieces(std::vector<dvec2> polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return {};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (segments_cross(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n]))
        return {};
    }
  if (twice_signed_area(polygon) < 0.0) std::reverse(polygon.begin(), polygon.end());
  if (is_convex(polygon)) return {polygon};

  // Ear clipping over indices into `polygon`.
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  std::vector<std::vector<std::size_t>> pieces;
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::size_t ia = ring[(k + ring.size() - 1) % ring.size()], ib = ring[k],
                        ic = ring[(k + 1) % ring.size()];
      const dvec2 &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
      if (cross(a, b, c) <= 1e-12) continue;
      bool empty = true;
      for (std::size_t q : ring)
        if (q != ia && q != ib && q != ic && polygon[q] != a && polygon[q] != b &&
            polygon[q] != c && inside_triangle(polygon[q], a, b, c)) {
          empty = false;
          break;
        }
      if (!empty) continue;
      pieces.push_back({ia, ib, ic});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
      break;
    }
    if (!clipped) return {};
  }
  pieces.push_back(ring);

  // Hertel–Mehlhorn: merge two pieces across a shared diagonal while the union stays convex.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < pieces.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < pieces.size() && !merged; ++j) {
        const auto& p = pieces[i];
        const auto& q = pieces[j];
        for (std::size_t a = 0; a < p.size() && !merged; ++a) {
          const std::size_t u = p[a], v = p[(a + 1) % p.size()];
          for (std::size_t b = 0; b < q.size(); ++b) {
            if (q[b] != v || q[(b + 1) % q.size()] != u) continue;
            // p runs u -> v, q runs v -> u: the union is p up to u, then q from u round to v.
            std::vector<std::size_t> joined;
            for (std::size_t k = 0; k < p.size(); ++k) joined.push_back(p[(a + 1 + k) % p.size()]);
            joined.pop_back();  // u again comes from q
            for (std::size_t k = 0; k + 1 < q.size(); ++k)
              joined.push_back(q[(b + 1 + k) % q.size()]);
            std::vector<dvec2> pts;
            for (std::size_t k : joined) pts.push_back(polygon[k]);
            if (!is_convex(pts)) break;
            pieces[i] = joined;
            pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
            merged = true;
            break;
          }
        }
      }
  }
  std::vector<std::vector<dvec2>> out;
  for (const auto& piece : pieces) {
    std::vector<dvec2> pts;
    for (std::size_t k : piece) pts.push_back(polygon[k]);
    out.push_back(pts);
  }
  return out;
}

}  // namespace aeoss
