#include "raycast/visibility_compare.hpp"

#include <catch2/catch.hpp>

#include "raycast/flicker.hpp"

using namespace aeoss;

namespace {

/// Three objects of one face each: a solid's wall facing south (face 0), a level decal
/// (face 1), level terrain (face 2).
Environment three_layers() {
  Environment env;
  env.faces.resize(3);
  for (std::uint32_t f = 0; f < 3; ++f) env.faces[f].object = f;
  env.faces[0].normal = {0.0, -1.0, 0.0};
  env.faces[1].normal = env.faces[2].normal = {0.0, 0.0, 1.0};
  env.objects = {{"block", {}, Layer::solid, 0, 1},
                 {"pad", {}, Layer::decal, 1, 1},
                 {"ground", {}, Layer::terrain, 2, 1}};
  return env;
}

struct Pair {
  FaceIdImage scan_face;
  DepthImage scan_depth;
  Visibility ray;
};

/// 9×9 images: the scan-line sees `scan` at `scan_depth` everywhere, the ray the same
/// except a 5×5 block in the middle where it sees `ray` at `ray_depth`.
Pair block_case(unsigned scan, float scan_depth, unsigned ray, float ray_depth) {
  Pair p{FaceIdImage(9, 9, scan),
         DepthImage(9, 9, scan_depth),
         {FaceIdImage(9, 9, scan), DepthImage(9, 9, scan_depth)}};
  for (int y = 2; y < 7; ++y)
    for (int x = 2; x < 7; ++x) {
      p.ray.face.at(x, y) = ray;
      p.ray.depth.at(x, y) = ray_depth;
    }
  return p;
}

}  // namespace

TEST_CASE("identical answers agree everywhere", "[compare]") {
  const Environment env = three_layers();
  const Pair p = block_case(2, 100.0f, 2, 100.0f);
  const Comparison c = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  CHECK(c.agreement == 1.0);
  CHECK(c.agreeing == 81);
  CHECK(c.edge_disagreement + c.interior_disagreement + c.coplanar == 0);
  CHECK(c.pairs.empty());
}

TEST_CASE("a block of disagreement splits into edge and interior elements", "[compare]") {
  const Environment env = three_layers();
  // The ray sees the block nearer than the ground the scan-line shows: the scan-line's
  // order is wrong. Of the 5×5 block, the 3×3 core is interior, the ring of 16 is edge.
  const Pair p = block_case(2, 100.0f, 0, 50.0f);
  const Comparison c = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  CHECK(c.agreeing == 81 - 25);
  CHECK(c.edge_disagreement == 16);
  CHECK(c.interior_disagreement == 9);
  CHECK(c.scan_line_wrong == 9);
  CHECK(c.ray_casting_wrong == 0);
  CHECK(c.agreement == Approx(56.0 / 81.0));
  REQUIRE(c.pairs.size() == 1);
  CHECK(c.pairs[0].scan_object == 2);
  CHECK(c.pairs[0].ray_object == 0);
  CHECK(c.pairs[0].edge == 16);
  CHECK(c.classes.at(4, 4) == PixelClass::scan_line_wrong);
  CHECK(c.classes.at(2, 2) == PixelClass::edge);
  CHECK(c.classes.at(0, 0) == PixelClass::agree);
}

TEST_CASE("the farther answer in an interior is the wrong one", "[compare]") {
  const Environment env = three_layers();
  const Pair p = block_case(0, 50.0f, 2, 100.0f);  // the ray missed the nearer block
  const Comparison c = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  CHECK(c.ray_casting_wrong == 9);
  CHECK(c.scan_line_wrong == 0);
  // Sky counts as infinitely far.
  const Pair sky = block_case(0, 50.0f, no_face, INFINITY);
  const Comparison s = compare_visibility(env, sky.scan_face, sky.scan_depth, sky.ray);
  CHECK(s.ray_casting_wrong == 9);
  CHECK(object_name(env, s.pairs[0].ray_object) == "sky");
}

TEST_CASE("coplanar layers are resolved by their stated priority", "[compare]") {
  const Environment env = three_layers();
  // Scan-line shows the pad, the ray the ground at the same depth: the priority says
  // pad, so this is coplanar (a ray-casting failure), not interior disagreement. For
  // coplanar faces only the scan-line's edges count, so the whole block is judged.
  const Pair a = block_case(1, 1000.0f, 2, 1000.05f);
  const Comparison ca = compare_visibility(env, a.scan_face, a.scan_depth, a.ray);
  CHECK(ca.coplanar == 25);
  CHECK(ca.interior_disagreement == 0);
  // The other way round, the scan-line broke the priority.
  const Pair b = block_case(2, 1000.0f, 1, 1000.05f);
  const Comparison cb = compare_visibility(env, b.scan_face, b.scan_depth, b.ray);
  CHECK(cb.scan_line_wrong == 25);
  CHECK(cb.coplanar == 0);
  // Beyond the tolerance (1 mm + 1e-4 of the distance = 0.101 m) depth decides.
  const Pair far = block_case(1, 1000.0f, 2, 1000.2f);
  CHECK(compare_visibility(env, far.scan_face, far.scan_depth, far.ray).ray_casting_wrong ==
        9);  // 3×3 core
  // Speckle in the ray's image does not make coplanar elements edges: a checkerboard
  // of pad and ground in the ray's answer over the scan-line's uniform pad.
  Pair speckle = block_case(1, 1000.0f, 1, 1000.0f);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x)
      if ((x + y) % 2) speckle.ray.face.at(x, y) = 2;
  const Comparison cs = compare_visibility(env, speckle.scan_face, speckle.scan_depth, speckle.ray);
  CHECK(cs.coplanar == 40);
  CHECK(cs.edge_disagreement == 0);
}

TEST_CASE("equal depths on faces that intersect are their edge, not coplanar layers", "[compare]") {
  const Environment env = three_layers();
  // The scan-line shows the wall everywhere at 100 m (its base drawn over the ground);
  // the ray sees the ground from row 4 down: at 100 m on row 4, where the wall runs into
  // the ground, and nearer below it.
  Pair p{FaceIdImage(9, 9, 0),
         DepthImage(9, 9, 100.0f),
         {FaceIdImage(9, 9, 0), DepthImage(9, 9, 100.0f)}};
  for (int y = 4; y < 9; ++y)
    for (int x = 0; x < 9; ++x) {
      p.ray.face.at(x, y) = 2;
      p.ray.depth.at(x, y) = 100.0f - 2.0f * static_cast<float>(y - 4);
    }
  const Comparison c = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  CHECK(c.coplanar == 0);
  CHECK(c.edge_disagreement == 9);  // the line of intersection, an edge in the ray's image
  CHECK(c.scan_line_wrong == 4 * 9);
  CHECK(c.classes.at(4, 4) == PixelClass::edge);
  // The same picture with a level pad for the wall, seen by both methods above row 4, is
  // coplanar layers on row 4.
  Pair layers = p;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) {
      layers.scan_face.at(x, y) = 1;
      if (y < 4) layers.ray.face.at(x, y) = 1;
    }
  const Comparison l = compare_visibility(env, layers.scan_face, layers.scan_depth, layers.ray);
  CHECK(l.coplanar == 9);
  CHECK(l.edge_disagreement == 0);
  CHECK(l.scan_line_wrong == 4 * 9);
}

TEST_CASE("an isolated ray through a surface is a hole", "[compare]") {
  const Environment env = three_layers();
  Pair p = block_case(0, 50.0f, 0, 50.0f);
  p.ray.face.at(4, 4) = 2;
  p.ray.depth.at(4, 4) = 60.0f;
  const Comparison c = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  CHECK(c.edge_disagreement == 1);
  CHECK(c.ray_casting_holes == 1);
  CHECK(c.scan_line_holes == 0);
  // A thin member one method samples and the other misses is no hole: the background
  // is around it in both.
  Pair member = block_case(2, 100.0f, 2, 100.0f);
  member.scan_face.at(4, 4) = 0;
  member.scan_depth.at(4, 4) = 50.0f;
  const Comparison m = compare_visibility(env, member.scan_face, member.scan_depth, member.ray);
  CHECK(m.edge_disagreement == 1);
  CHECK(m.ray_casting_holes == 0);
  CHECK(m.scan_line_holes == 0);
}

TEST_CASE("comparisons accumulate", "[compare]") {
  const Environment env = three_layers();
  // Two frames: one where the scan-line is wrong (the ray's block is nearer), one where
  // ray casting is (its block is farther than what the scan-line drew).
  const Pair p = block_case(2, 100.0f, 0, 50.0f);
  const Pair q = block_case(2, 100.0f, 1, 150.0f);
  const Comparison a = compare_visibility(env, p.scan_face, p.scan_depth, p.ray);
  const Comparison b = compare_visibility(env, q.scan_face, q.scan_depth, q.ray);
  REQUIRE(b.ray_casting_wrong == 9);
  Comparison total;
  accumulate(total, b);
  accumulate(total, a);
  CHECK(total.pixels == 162);
  CHECK(total.agreeing == 2 * 56);
  CHECK(total.agreement == Approx(112.0 / 162.0));
  CHECK(total.edge_disagreement == 32);
  CHECK(total.interior_disagreement == 18);
  CHECK(total.scan_line_wrong == 9);
  CHECK(total.ray_casting_wrong == 9);
  // Pairs kept apart, in the documented order (equal counts: by object indices).
  REQUIRE(total.pairs.size() == 2);
  CHECK(total.pairs[0].ray_object == 0);
  CHECK(total.pairs[0].scan_line_wrong == 9);
  CHECK(total.pairs[1].ray_object == 1);
  CHECK(total.pairs[1].ray_casting_wrong == 9);
  // The same frame twice merges into its pair.
  accumulate(total, a);
  REQUIRE(total.pairs.size() == 2);
  CHECK(total.pairs[0].scan_line_wrong == 18);
  CHECK(total.pairs[0].edge == 32);
  const std::vector<std::uint8_t> rgb = false_colour(a, p.scan_face);
  REQUIRE(rgb.size() == 81 * 3);
  const std::size_t centre = 3 * (4 * 9 + 4);
  CHECK(rgb[centre] == 255);
  CHECK(rgb[centre + 1] == 0);
  CHECK_THROWS_AS(compare_visibility(env, FaceIdImage(3, 3), DepthImage(3, 3), p.ray),
                  std::invalid_argument);
}

TEST_CASE("flicker counts change where the content is static", "[flicker]") {
  // Element 0 blinks 0/100 each frame over a static reference; element 1's reference
  // changes by 50 (content moved), so its change does not count.
  std::vector<ToneImage> method, reference;
  for (int k = 0; k < 4; ++k) {
    ToneImage m(2, 1), r(2, 1);
    m.pixels = {k % 2 ? 100.0f : 0.0f, k % 2 ? 100.0f : 0.0f};
    r.pixels = {40.0f, 50.0f * static_cast<float>(k)};
    method.push_back(m);
    reference.push_back(r);
  }
  const Flicker f = measure_flicker(method, reference);
  CHECK(f.frame_pairs == 3);
  CHECK(f.static_elements == 3);
  CHECK(f.flicker == Approx(100.0));
  CHECK(f.blink_fraction == Approx(1.0));
  CHECK(measure_flicker(reference, reference).flicker == 0.0);
  CHECK(measure_flicker({method[0]}, {reference[0]}).frame_pairs == 0);
  CHECK_THROWS_AS(measure_flicker(method, {reference[0]}), std::invalid_argument);
}
