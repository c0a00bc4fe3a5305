// Ground truth: object and class images against the tape's face ids, unoccluded pixels
// against a render of the object alone, occlusion, COCO run-length masks, union areas.
#include "analysis/truth.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "app/render.hpp"
#include "app/truth_verb.hpp"
#include "output/tape.hpp"
#include "output/truth_image.hpp"
#include "scenes.hpp"

using namespace aeoss;

namespace {

const std::string complex_objects = R"(
[[object]]
model = "box_building"
name = "front"
at = { east = -6, north = 150 }
size = { length = 8, width = 10, height = 6 }
[[object]]
model = "box_building"
name = "back"
at = { east = 2, north = 200 }
size = { length = 10, width = 14, height = 14 }
[[object]]
model = "missile_launcher"
name = "missile"
at = { east = 14, north = 170 }
heading = 70
size = { length = 12, diameter = 1.2 }
[[object]]
model = "lattice_tower"
name = "mast"
class = "mast"
at = { east = -20, north = 230 }
size = { width = 4, height = 20 }
levels = 5
)";

double coverage_of(const TruthLegend& legend, const std::vector<double>& coverage,
                   std::uint32_t id) {
  double sum = 0.0;
  for (std::uint32_t p : legend.objects[id - 1].parts) sum += coverage[p];
  return sum;
}

/// Renders dir/path.toml into dir/out with the truth, and the tape if asked, quietly.
void render_with_truth(const std::filesystem::path& dir, bool tape) {
  RenderOptions o;
  o.flightpath = dir / "path.toml";
  o.out = dir / "out";
  o.tape = tape;
  o.truth = true;
  o.quiet = true;
  run_render(o);
}

/// COCO's uncompressed RLE decoded on its own: alternate runs, outside first, down each
/// column then the next; the mask row by row (empty when the counts do not add up).
std::vector<char> decode_rle(const std::vector<std::size_t>& counts, int w, int h) {
  std::vector<char> mask(static_cast<std::size_t>(w * h), 0);
  std::size_t at = 0;
  bool inside = false;
  for (const std::size_t n : counts) {
    for (std::size_t k = 0; k < n; ++k, ++at) {
      if (at >= mask.size()) return {};
      const std::size_t x = at / static_cast<std::size_t>(h), y = at % static_cast<std::size_t>(h);
      mask[y * static_cast<std::size_t>(w) + x] = inside;
    }
    inside = !inside;
  }
  return at == mask.size() ? mask : std::vector<char>{};
}

std::uint32_t id_named(const TruthLegend& legend, const std::string& name) {
  for (const TruthObject& o : legend.objects)
    if (o.name == name) return o.id;
  FAIL("no object " << name);
  return 0;
}

}  // namespace

TEST_CASE("union area of convex polygons", "[truth]") {
  const std::vector<dvec2> a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<dvec2> b = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  const std::vector<dvec2> c = {{2, 0}, {4, 0}, {4, 2}, {2, 2}};  // shares a's right edge
  const std::vector<dvec2> inner = {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};
  std::vector<dvec2> clockwise(b.rbegin(), b.rend());
  CHECK(union_area({a}) == Approx(4.0));
  CHECK(union_area({a, b}) == Approx(7.0));
  CHECK(union_area({a, clockwise}) == Approx(7.0));
  CHECK(union_area({a, a}) == Approx(4.0));
  CHECK(union_area({a, c}) == Approx(8.0));
  CHECK(union_area({a, inner}) == Approx(4.0));
  CHECK(union_area({a, b, c, inner, a}) == Approx(4.0 + 4.0 + 3.0 - 1.0));
  // A triangle of area 2 over a square's corner, overlapping it by [1, 2]².
  CHECK(union_area({a, {{1, 1}, {3, 1}, {1, 3}}}) == Approx(4.0 + 2.0 - 1.0));
}

TEST_CASE("union area of polygons that share edges, as a solid's faces do", "[truth]") {
  // A 4 × 4 grid of unit squares, alternately wound: every inner edge is shared.
  std::vector<std::vector<dvec2>> grid;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      std::vector<dvec2> q = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
      if ((i + j) % 2) std::reverse(q.begin(), q.end());
      grid.push_back(q);
    }
  CHECK(union_area(grid) == Approx(16.0));
  // A regular hexagon of radius 2 as a fan of six triangles about its centre.
  std::vector<std::vector<dvec2>> fan;
  const double r = 2.0, pi = std::acos(-1.0);
  for (int k = 0; k < 6; ++k)
    fan.push_back({{0.0, 0.0},
                   {r * std::cos(k * pi / 3), r * std::sin(k * pi / 3)},
                   {r * std::cos((k + 1) * pi / 3), r * std::sin((k + 1) * pi / 3)}});
  CHECK(union_area(fan) == Approx(1.5 * std::sqrt(3.0) * r * r));
  // A square over the grid's corner, across its shared edges: [3, 5]² adds 3.
  grid.push_back({{3, 3}, {5, 3}, {5, 5}, {3, 5}});
  CHECK(union_area(grid) == Approx(19.0));
  // The same square twice (edges in the same direction, not shared) counts once.
  grid.push_back({{3, 3}, {5, 3}, {5, 5}, {3, 5}});
  CHECK(union_area(grid) == Approx(19.0));
  // Two squares meeting along half an edge: nothing is shared exactly, area 2.
  CHECK(union_area({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0.5}, {2, 0.5}, {2, 1.5}, {1, 1.5}}}) ==
        Approx(2.0));
}

TEST_CASE("object and class images follow the tape's face ids through face -> object", "[truth]") {
  const auto dir = test::scratch_dir("truth-tape");
  std::ofstream(dir / "scene.toml") << test::scene_text(complex_objects);
  std::ofstream(dir / "path.toml")
      << test::path_text("missile", 0.3, 240, 180, 12.0, 9.0,
                         {{0.0, 29.9985, -86.0002, 40.0}, {0.3, 29.9988, -86.0001, 35.0}});
  render_with_truth(dir, true);
  const Environment env = compile_scene(dir / "scene.toml");
  const auto seq = dir / "out" / "path";
  std::map<std::string, std::uint32_t> id_of_name;
  std::map<std::uint32_t, std::string> class_of_id;
  std::ifstream legend_file(seq / "truth" / "legend.json");
  const auto legend = nlohmann::json::parse(legend_file);
  std::map<std::uint32_t, std::string> class_names;
  for (const auto& c : legend.at("classes")) class_names[c.at("id")] = c.at("name");
  for (const auto& ob : legend.at("objects")) {
    id_of_name[ob.at("name")] = ob.at("id");
    class_of_id[ob.at("id")] = class_names.at(ob.at("class_id"));
  }
  CHECK(class_of_id.at(id_of_name.at("missile")) == "missile");
  CHECK(class_of_id.at(id_of_name.at("front")) == "building");
  CHECK(class_of_id.at(id_of_name.at("mast")) == "mast");  // the class key
  for (int f = 1; f <= 3; ++f) {
    const std::string name = "frame_000" + std::to_string(f) + ".exr";
    const TapeFrame tape = read_tape_frame(seq / "tape" / name);
    const TruthImage truth = read_truth_image(seq / "truth" / name);
    std::size_t seen = 0;
    for (std::size_t i = 0; i < tape.face.size(); ++i) {
      const unsigned face = tape.face.pixels[i];
      if (face == no_face) {
        REQUIRE(truth.object.pixels[i] == 0u);
        REQUIRE(truth.category.pixels[i] == 0u);
        continue;
      }
      // The tape's face -> its part -> the scene object's name -> the legend's id.
      const std::string part = env.objects[env.faces[face].object].name;
      const std::uint32_t expected = id_of_name.at(part.substr(0, part.find('#')));
      REQUIRE(truth.object.pixels[i] == expected);
      REQUIRE(class_names.at(truth.category.pixels[i]) == class_of_id.at(expected));
      REQUIRE(truth.range.pixels[i] == tape.depth.pixels[i]);
      seen += expected == id_of_name.at("missile") ? 1 : 0;
    }
    CHECK(seen > 50);
  }
  // COCO: one image per frame, categories, and each annotation's RLE decodes to the mask.
  std::ifstream coco_file(seq / "truth" / "coco.json");
  const auto coco = nlohmann::json::parse(coco_file);
  CHECK(coco.at("images").size() == 3);
  CHECK(coco.at("categories").size() == legend.at("classes").size());
  int checked = 0;
  for (const auto& a : coco.at("annotations")) {
    const int frame = a.at("image_id");
    const TruthImage truth =
        read_truth_image(seq / "truth" / ("frame_000" + std::to_string(frame) + ".exr"));
    const std::uint32_t id = a.at("object_id");
    const int h = a.at("segmentation").at("size").at(0), w = a.at("segmentation").at("size").at(1);
    REQUIRE(w == truth.object.width);
    REQUIRE(h == truth.object.height);
    const std::vector<char> mask =
        decode_rle(a.at("segmentation").at("counts").get<std::vector<std::size_t>>(), w, h);
    REQUIRE(mask.size() == static_cast<std::size_t>(w * h));
    std::size_t area = 0;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const bool is = truth.object.at(x, y) == id;
        REQUIRE(static_cast<bool>(mask[static_cast<std::size_t>(y * w + x)]) == is);
        if (!is) continue;
        ++area;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    CHECK(a.at("area").get<std::size_t>() == area);
    if (area > 0) {
      CHECK(a.at("bbox") == nlohmann::json{x0, y0, x1 - x0 + 1, y1 - y0 + 1});
    }
    CHECK(a.at("iscrowd") == 0);
    ++checked;
  }
  CHECK(checked >= 9);
  std::filesystem::remove_all(dir);
}

TEST_CASE("unoccluded pixels equal a render of the object alone", "[truth]") {
  const Environment env = test::scene(complex_objects);
  const TruthLegend legend = make_legend(env);
  int compared = 0;
  for (const dvec3 eye : {dvec3(0, 0, 30), dvec3(20, 60, 12), dvec3(-30, 100, 50)}) {
    FrameSpec spec = test::looking_north(eye);
    // Aim at the missile so every object is in or near the window.
    const dvec3 to = glm::normalize(dvec3(10, 180, 3) - eye);
    const dvec3 right = glm::normalize(glm::cross(to, dvec3(0, 0, 1)));
    spec.camera.axes = dmat3(to, right, glm::cross(right, to));
    for (const char* name : {"front", "back", "missile", "mast"}) {
      const std::uint32_t id = id_named(legend, name);
      const Footprint print = footprint(env, legend.objects[id - 1].parts, spec.camera);
      // The object alone: its own [[object]] table in a scene with nothing else.
      const std::string only = [&] {
        const std::size_t start = complex_objects.find("name = \"" + std::string(name) + "\"");
        const std::size_t begin = complex_objects.rfind("[[object]]", start);
        const std::size_t end = complex_objects.find("[[object]]", start);
        return complex_objects.substr(begin, end == std::string::npos ? end : end - begin);
      }();
      const Environment alone = test::scene(only);
      const TruthLegend alone_legend = make_legend(alone);
      ToneCache cache(alone);
      std::vector<double> coverage;
      frames_one_to_three(alone, spec, cache, coverage);
      const double rendered = coverage_of(alone_legend, coverage, id_named(alone_legend, name));
      INFO(name << " from " << eye.x << "," << eye.y << "," << eye.z);
      if (rendered < 1.0) {  // out of the window from here
        CHECK(print.pixels < 1.0);
        continue;
      }
      ++compared;
      // Anti-aliasing rounds each element's share of a shared sample mask to 1/64.
      CHECK(print.pixels == Approx(rendered).epsilon(0.004).margin(0.5));
    }
  }
  CHECK(compared >= 10);
}

TEST_CASE("the id images and masks follow any face-id image, element by element", "[truth]") {
  // Faces drawn at random from each object's first and last (neighbours in the face
  // list across objects) and nothing; rows of widths that are and are not multiples of
  // four. The reference maps every element on its own.
  const Environment env = test::scene(complex_objects);
  const TruthLegend legend = make_legend(env);
  std::vector<unsigned> pool = {no_face};
  for (const Object& o : env.objects) {
    pool.push_back(o.first_face);
    pool.push_back(o.first_face + o.face_count - 1);
  }
  std::uint32_t state = 5;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (const int w : {37, 40, 3, 1}) {
    // Rows of random runs, then for each object and its neighbour in the face list its
    // last face up to each place in the row and the neighbour's first after it.
    const int random_rows = 9, pairs = static_cast<int>(env.objects.size()) - 1;
    const int h = random_rows + pairs * std::max(1, w - 1);
    FaceIdImage faces(w, h);
    DepthImage depth(w, h);
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const auto y = static_cast<int>(i / static_cast<std::size_t>(w)),
                 x = static_cast<int>(i % static_cast<std::size_t>(w));
      if (y >= random_rows) {
        const int pair = (y - random_rows) / std::max(1, w - 1);
        const int split = 1 + (y - random_rows) % std::max(1, w - 1);
        const Object& a = env.objects[static_cast<std::size_t>(pair)];
        faces.pixels[i] = x < split ? a.first_face + a.face_count - 1 : a.first_face + a.face_count;
      } else if (i == 0 || next() % 4 == 0) {  // runs of 1 to 12 of one face
        faces.pixels[i] = pool[next() % pool.size()];
      } else {
        faces.pixels[i] = faces.pixels[i - 1];
      }
      depth.pixels[i] = 10.0f + static_cast<float>(next() % 1000) * 0.5f;
    }
    const FrameSpec spec = test::looking_north({0, 0, 5}, w, h);
    const std::vector<double> coverage(env.objects.size(), 0.0);
    const FrameTruth truth = frame_truth(env, legend, spec.camera, faces, depth, coverage, 4.0);
    const Image<std::uint32_t> object_ids = truth.ids.object_image(),
                               class_ids = truth.ids.category_image();
    std::map<std::uint32_t, std::tuple<int, int, int, int, std::uint64_t, float>> masks;
    Image<std::uint32_t> expected(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const unsigned f = faces.at(x, y);
        const std::uint32_t id = f == no_face ? 0u : legend.id_of(env, f);
        expected.at(x, y) = id;
        INFO("width " << w << ", element " << x << "," << y);
        REQUIRE(object_ids.at(x, y) == id);
        REQUIRE(class_ids.at(x, y) == (id == 0 ? 0u : legend.objects[id - 1].class_id));
        if (id == 0) continue;
        auto [it, added] = masks.try_emplace(id, x, y, x, y, 0, depth.at(x, y));
        auto& [x0, y0, x1, y1, count, nearest] = it->second;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        ++count;
        nearest = std::min(nearest, depth.at(x, y));
      }
    std::size_t with_mask = 0;
    for (const auto& [id, mask] : masks)
      with_mask += legend.objects[id - 1].layer != Layer::terrain;
    CHECK(static_cast<std::size_t>(
              std::count_if(truth.objects.begin(), truth.objects.end(),
                            [](const ObjectTruth& t) { return t.has_mask; })) == with_mask);
    for (const ObjectTruth& t : truth.objects) {
      const auto it = masks.find(t.id);
      INFO("width " << w << ", object " << t.id);
      REQUIRE(t.has_mask == (it != masks.end()));
      if (!t.has_mask) continue;
      const auto& [x0, y0, x1, y1, count, nearest] = it->second;
      CHECK(t.bbox[0] == x0);
      CHECK(t.bbox[1] == y0);
      CHECK(t.bbox[2] == x1 - x0 + 1);
      CHECK(t.bbox[3] == y1 - y0 + 1);
      CHECK(t.mask_pixels == count);
      CHECK(t.nearest_range == static_cast<double>(nearest));
      CHECK(t.rle == coco_rle(expected, t.id));  // the runs' mask, as the whole image's
    }
  }
}

TEST_CASE("an object's run-length mask leaves out what else lies in its box", "[truth]") {
  // Two objects and the sky interleaved, each inside the other's box: f front, b back,
  // . nothing. In the second pattern their boxes start below the top line and end on
  // the bottom one, so that a column's last element and the next column's first are
  // not neighbours.
  const Environment env = test::scene(complex_objects);
  const TruthLegend legend = make_legend(env);
  const std::vector<std::string> pattern = {"..ffbb.", "bbff.fb", "fbbfffb", ".bfbb..", "ff.bbf."};
  std::vector<std::string> lower = pattern;
  lower.insert(lower.begin(), ".......");
  for (const std::vector<std::string>& rows : {pattern, lower}) {
    const int w = static_cast<int>(rows[0].size()), h = static_cast<int>(rows.size());
    FaceIdImage faces(w, h);
    const DepthImage depth(w, h, 50.0f);
    Image<std::uint32_t> expected(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const char c = rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
        const std::uint32_t id = c == '.' ? 0u : id_named(legend, c == 'f' ? "front" : "back");
        faces.at(x, y) =
            id == 0 ? no_face : env.objects[legend.objects[id - 1].parts[0]].first_face;
        expected.at(x, y) = id;
      }
    const FrameSpec spec = test::looking_north({0, 0, 5}, w, h);
    const FrameTruth truth = frame_truth(env, legend, spec.camera, faces, depth,
                                         std::vector<double>(env.objects.size(), 0.0), 4.0);
    int checked = 0;
    for (const ObjectTruth& t : truth.objects) {
      if (!t.has_mask) continue;
      INFO("object " << legend.objects[t.id - 1].name << ", " << h << " lines");
      CHECK(t.rle == coco_rle(expected, t.id));
      const std::vector<char> mask = decode_rle({t.rle.begin(), t.rle.end()}, w, h);
      REQUIRE(mask.size() == expected.size());
      for (std::size_t i = 0; i < mask.size(); ++i)
        CHECK((mask[i] != 0) == (expected.pixels[i] == t.id));
      ++checked;
    }
    CHECK(checked == 2);
  }
}

TEST_CASE("a frame's truth record is written as nlohmann::json writes it", "[truth]") {
  // The record's text, written directly, against the same record built as a tree and
  // dumped: byte for byte, for frames with and without objects in view, and for names
  // that need escapes.
  const Environment env = test::scene(complex_objects);
  TruthLegend legend = make_legend(env);
  int renamed = 0;
  for (TruthObject& o : legend.objects) {
    if (o.layer == Layer::terrain) continue;
    if (renamed == 0) o.name = "quote \" backslash \\ tab \t newline \n bell \x07 \x1f é ∑";
    if (renamed == 1) o.category = "x\r\b\f/";
    ++renamed;
  }
  int frames = 0, listed = 0;
  for (const dvec3 eye : {dvec3(0, 0, 30), dvec3(20, 60, 12), dvec3(0, -5000, 3)}) {
    FrameSpec spec = test::looking_north(eye);
    spec.frame = 7 + frames;
    spec.time = 0.1 * frames - 1e-7;
    spec.geodetic = {46.5, -7.25, 1234.5};
    spec.attitude.heading = 359.99999999999994;
    spec.attitude.pitch = -1e-20;
    if (frames == 1) spec.geodetic.height = std::numeric_limits<double>::quiet_NaN();  // null
    ToneCache cache(env);
    std::vector<double> coverage;
    const ToneFrame frame = frames_one_to_three(env, spec, cache, coverage);
    const FrameTruth truth =
        frame_truth(env, legend, spec.camera, frame.face, frame.depth, coverage, 4.0);
    nlohmann::json tree = frame_truth_json(spec, legend, truth, "truth/frame_0007.exr");
    tree["file"] = "frame_0007.png";
    INFO("from " << eye.x << "," << eye.y << "," << eye.z << ": " << truth.objects.size()
                 << " objects");
    CHECK(frame_truth_text(spec, legend, truth, "truth/frame_0007.exr", "frame_0007.png") ==
          tree.dump());
    listed += static_cast<int>(truth.objects.size());
    ++frames;
  }
  CHECK(listed >= 6);  // the renamed objects among them
}

TEST_CASE("a mask of thousands of runs is written as nlohmann::json writes it", "[truth]") {
  // Counts of every length of digits, more of them than one buffer of text holds.
  FrameTruth truth;
  truth.ids.width = 1000;
  truth.ids.height = 7;
  ObjectTruth o;
  for (std::uint32_t i = 0; i < 5000; ++i)
    o.rle.push_back(i % 5 == 0 ? 0u : i % 5 == 1 ? 4294967295u : i * 7919u % (1u << (i % 31)));
  truth.objects.push_back(o);
  truth.objects.push_back(ObjectTruth{});  // no counts
  const std::vector<std::string> texts = segmentation_texts(truth);
  REQUIRE(texts.size() == 2);
  CHECK(texts[0] == nlohmann::json({{"counts", o.rle}, {"size", {7, 1000}}}).dump());
  CHECK(texts[1] ==
        nlohmann::json({{"counts", nlohmann::json::array()}, {"size", {7, 1000}}}).dump());
}

TEST_CASE("an object half behind a wall is half visible", "[truth]") {
  // A 10 m wide box 100 m north; a wall 50 m north covering everything west of the
  // boresight. The camera at the box's mid height sees only its south face.
  const Environment env = test::scene(R"(
[[object]]
model = "box_building"
name = "target"
at = { east = 0, north = 100 }
size = { length = 4, width = 10, height = 10 }
[[object]]
model = "box_building"
name = "wall"
at = { east = -15, north = 50 }
heading = 90
size = { length = 30, width = 1, height = 30 }
)");
  const TruthLegend legend = make_legend(env);
  const FrameSpec spec = test::looking_north({0, 0, 5});
  ToneCache cache(env);
  std::vector<double> coverage;
  const ToneFrame frame = frames_one_to_three(env, spec, cache, coverage);
  const FrameTruth truth =
      frame_truth(env, legend, spec.camera, frame.face, frame.depth, coverage, 4.0);
  const std::uint32_t id = id_named(legend, "target");
  const auto it = std::find_if(truth.objects.begin(), truth.objects.end(),
                               [&](const ObjectTruth& t) { return t.id == id; });
  REQUIRE(it != truth.objects.end());
  CHECK(it->visible_fraction == Approx(0.5).margin(0.01));
  CHECK_FALSE(it->truncated);
  CHECK_FALSE(it->below_threshold);
  CHECK(it->range == Approx(100.0).epsilon(0.01));
  // The nearest of its elements: the middle of the south face, 98 m ahead.
  CHECK(it->nearest_range == Approx(98.0).margin(0.02));
  CHECK(it->azimuth == Approx(0.0).margin(1e-9));
  // The box covers x in [160 - s, 160 + s]: the mask is the right half.
  CHECK(it->bbox[0] == 160);
  // Without the wall's faces in front, the same object is wholly visible.
  const FrameSpec wide = test::looking_north({0, 60, 5});  // the wall is behind the camera
  const ToneFrame clear = frames_one_to_three(env, wide, cache, coverage);
  const FrameTruth open =
      frame_truth(env, legend, wide.camera, clear.face, clear.depth, coverage, 4.0);
  for (const ObjectTruth& t : open.objects)
    if (t.id == id) CHECK(t.visible_fraction == Approx(1.0).margin(1e-6));
}

namespace {

/// A solid of the given corners and faces (corner indices, counter-clockwise from
/// outside) appended to `env` as one object.
void add_solid(Environment& env, const std::vector<dvec3>& corners,
               const std::vector<std::vector<std::uint32_t>>& faces) {
  const auto base = static_cast<std::uint32_t>(env.vertices.size());
  env.vertices.insert(env.vertices.end(), corners.begin(), corners.end());
  Object o;
  o.name = "solid" + std::to_string(env.objects.size());
  o.first_face = static_cast<std::uint32_t>(env.faces.size());
  o.face_count = static_cast<std::uint32_t>(faces.size());
  for (const auto& f : faces) {
    Face face;
    for (std::uint32_t k : f) face.vertices.push_back(base + k);
    const dvec3 a = env.vertices[face.vertices[0]], b = env.vertices[face.vertices[1]],
                c = env.vertices[face.vertices[2]];
    face.normal = glm::normalize(glm::cross(b - a, c - a));
    face.offset = glm::dot(face.normal, a);
    face.object = static_cast<std::uint32_t>(env.objects.size());
    env.faces.push_back(face);
  }
  env.objects.push_back(o);
}

/// A prism over a counter-clockwise polygon (seen from above), from z0 up to z1: the cap
/// split into the given convex pieces (indices into the polygon), the sides one quad
/// each; `open` leaves the top cap out.
void add_prism(Environment& env, const std::vector<dvec2>& ring, double z0, double z1,
               const std::vector<std::vector<std::uint32_t>>& pieces, bool open = false) {
  std::vector<dvec3> corners;
  for (const dvec2& p : ring) corners.push_back({p.x, p.y, z0});
  for (const dvec2& p : ring) corners.push_back({p.x, p.y, z1});
  const auto n = static_cast<std::uint32_t>(ring.size());
  std::vector<std::vector<std::uint32_t>> faces;
  for (const auto& piece : pieces) {
    faces.push_back(std::vector<std::uint32_t>(piece.rbegin(), piece.rend()));  // bottom
    if (!open) {
      std::vector<std::uint32_t> top;
      for (std::uint32_t k : piece) top.push_back(k + n);
      faces.push_back(top);
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) faces.push_back({k, (k + 1) % n, (k + 1) % n + n, k + n});
  add_solid(env, corners, faces);
}

}  // namespace

TEST_CASE("objects.csv quotes a name that holds a comma or a quote", "[truth]") {
  const auto dir = test::scratch_dir("truth-csv");
  std::ofstream(dir / "scene.toml")
      << test::scene_text(test::box_text("hangar, \"north\"", 0, 150, 8, 10, 6));
  std::ofstream(dir / "path.toml")
      << test::path_text("hangar, \"north\"", 0.1, 160, 120, 20.0, 15.0,
                         {{0.0, 29.9985, -86.0002, 40.0}, {0.1, 29.9986, -86.0002, 40.0}});
  render_with_truth(dir, false);
  // RFC 4180: fields split at commas outside quotes; a quoted field's "" is one quote.
  std::ifstream csv(dir / "out" / "path" / "truth" / "objects.csv");
  std::string header, line;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',') + 1;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    INFO(line);
    CHECK(static_cast<long>(fields.size()) == columns);
    CHECK(fields.at(3) == "hangar, \"north\"");
    ++rows;
  }
  CHECK(rows >= 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("coco.json and objects.csv are the same from frames kept and frames read back",
          "[truth]") {
  // One run keeps the text of every frame it writes; a run over part of the range reads
  // the other frames' records back. Both must give the same bytes, and coco.json must be
  // what nlohmann::json writes of its own tree. A high threshold marks small objects
  // below it (their annotations carry `ignore`).
  const auto dir = test::scratch_dir("truth-share");
  std::ofstream(dir / "scene.toml") << test::scene_text(complex_objects);
  std::ofstream(dir / "path.toml")
      << test::path_text("missile", 0.3, 240, 180, 12.0, 9.0,
                         {{0.0, 29.9985, -86.0002, 40.0}, {0.3, 29.9988, -86.0001, 35.0}});
  auto render = [&](const std::string& out, const std::string& frames) {
    RenderOptions o;
    o.flightpath = dir / "path.toml";
    o.out = dir / out;
    o.frames = frames;
    o.truth = true;
    o.truth_min_pixels = 200.0;
    o.quiet = true;
    run_render(o);
  };
  render("whole", "all");
  render("split", "3,1");
  render("split", "2");  // frames 1 and 3 read back from their records
  auto text = [&](const std::string& out, const std::string& file) {
    std::ifstream in(dir / out / "path" / "truth" / file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string coco = text("whole", "coco.json");
  CHECK(coco == text("split", "coco.json"));
  CHECK(text("whole", "objects.csv") == text("split", "objects.csv"));
  const nlohmann::json tree = nlohmann::json::parse(coco);
  CHECK(tree.dump() + "\n" == coco);
  CHECK(tree.at("images").size() == 3);
  std::size_t ignored = 0, kept = 0;
  for (const auto& a : tree.at("annotations")) (a.contains("ignore") ? ignored : kept) += 1;
  CHECK(ignored > 0);
  CHECK(kept > 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a convex solid projects to the hull of its corners, the union of its front faces",
          "[truth]") {
  // 0 a box; 1 an L-shaped prism (closed, not convex; each cap two convex pieces); 2 the
  // box without its top (convex, not closed); 3 a tall thin box, reaching behind the
  // cameras placed beside it.
  Environment env;
  add_prism(env, {{-4, 40}, {4, 40}, {4, 46}, {-4, 46}}, 0, 5, {{0, 1, 2, 3}});
  add_prism(env, {{10, 50}, {16, 50}, {16, 53}, {13, 53}, {13, 58}, {10, 58}}, 0, 6,
            {{0, 1, 2, 3, 5}, {5, 3, 4}});
  add_prism(env, {{-14, 45}, {-8, 45}, {-8, 50}, {-14, 50}}, 0, 4, {{0, 1, 2, 3}}, true);
  add_prism(env, {{2, -30}, {3, -30}, {3, 60}, {2, 60}}, -1, 1, {{0, 1, 2, 3}});
  const std::vector<char> convex = closed_convex_parts(env);
  REQUIRE(convex == std::vector<char>{1, 0, 0, 1});
  const std::vector<char> none(env.objects.size(), 0);
  int hulls = 0, near_cut = 0;
  for (const dvec3 eye : {dvec3(0, 0, 3), dvec3(-6, 20, 8), dvec3(30, 10, 2), dvec3(0, 0, 0.5),
                          dvec3(2.5, 10, 3), dvec3(-20, 0, 12), dvec3(15, 5, 20)}) {
    for (const double yaw : {0.0, 8.0, -14.0}) {
      FrameSpec spec = test::looking_north(eye, 320, 240, 40.0, 30.0);
      const double a = yaw * degrees;
      const dvec3 to(std::sin(a), std::cos(a), -0.1);
      const dvec3 u = glm::normalize(to), right = glm::normalize(glm::cross(u, dvec3(0, 0, 1)));
      spec.camera.axes = dmat3(u, right, glm::cross(right, u));
      for (std::uint32_t part = 0; part < env.objects.size(); ++part) {
        const Footprint hull = footprint(env, {part}, spec.camera, &convex);
        const Footprint faces = footprint(env, {part}, spec.camera, &none);
        INFO("part " << part << " from " << eye.x << "," << eye.y << "," << eye.z << " yaw "
                     << yaw);
        CHECK(hull.pixels == Approx(faces.pixels).epsilon(1e-9).margin(1e-9));
        CHECK(hull.truncated == faces.truncated);
        // With or without the list, the same test.
        CHECK(footprint(env, {part}, spec.camera).pixels == hull.pixels);
        if (convex[part] && hull.polygons.size() == 1 && faces.polygons.size() > 1) ++hulls;
        if (part == 3 && faces.pixels > 1.0 && hull.polygons.size() > 1) ++near_cut;
      }
    }
  }
  CHECK(hulls >= 7);     // the hull was drawn for the convex solids (in 7 views)
  CHECK(near_cut >= 2);  // and face by face where the near plane cuts them
}

TEST_CASE("an object cut by the frame edge is truncated", "[truth]") {
  const Environment env = test::scene(R"(
[[object]]
model = "box_building"
name = "edge"
at = { east = 18, north = 100 }
size = { length = 4, width = 10, height = 4 }
)");
  const TruthLegend legend = make_legend(env);
  const FrameSpec spec = test::looking_north({0, 0, 2});  // the window ends at east 17.6
  const Footprint print =
      footprint(env, legend.objects[id_named(legend, "edge") - 1].parts, spec.camera);
  CHECK(print.truncated);
  // Clipped to the window: the area a render of it (alone in the scene) covers.
  ToneCache cache(env);
  std::vector<double> coverage;
  frames_one_to_three(env, spec, cache, coverage);
  const double rendered = coverage_of(legend, coverage, id_named(legend, "edge"));
  REQUIRE(rendered > 100.0);
  CHECK(print.pixels == Approx(rendered).epsilon(1e-6));
  FrameSpec centred = spec;
  centred.camera.position.x = 18;
  CHECK_FALSE(
      footprint(env, legend.objects[id_named(legend, "edge") - 1].parts, centred.camera).truncated);
}

TEST_CASE("hidden objects across each side of the view are listed, those beyond it are not",
          "[truth]") {
  // A wall 50 m north fills the view. Behind it, boxes cross the window's left, right and
  // top sides 200 m north (where its bottom is below the ground) and its bottom side
  // 100 m north; one box lies wholly beyond the left side. Nothing of them is drawn.
  const Environment env = test::scene(
      test::box_text("wall", 0, 50, 1, 60, 60) + test::box_text("left", -35.3, 200, 4, 4, 10) +
      test::box_text("right", 35.3, 200, 4, 4, 10) + test::box_text("top", 0, 200, 4, 4, 60) +
      test::box_text("bottom", 0, 100, 4, 6, 10) + test::box_text("beyond", -100, 200, 4, 4, 10));
  const TruthLegend legend = make_legend(env);
  const FrameSpec spec = test::looking_north({0, 0, 20});  // at 200 m: east ±35.3, up to 46.3 m
  ToneCache cache(env);
  std::vector<double> coverage;
  const ToneFrame frame = frames_one_to_three(env, spec, cache, coverage);
  const FrameTruth truth =
      frame_truth(env, legend, spec.camera, frame.face, frame.depth, coverage, 4.0);
  auto listed = [&](const char* name) -> const ObjectTruth* {
    const std::uint32_t id = id_named(legend, name);
    for (const ObjectTruth& t : truth.objects)
      if (t.id == id) return &t;
    return nullptr;
  };
  for (const char* name : {"left", "right", "top", "bottom"}) {
    INFO(name);
    const ObjectTruth* t = listed(name);
    REQUIRE(t != nullptr);
    CHECK(t->visible_pixels == 0.0);
    CHECK(t->mask_pixels == 0);
    CHECK(t->visible_fraction == 0.0);
    CHECK(t->truncated);
    CHECK(t->unoccluded_pixels > 1.0);
    CHECK(t->unoccluded_pixels ==
          footprint(env, legend.objects[id_named(legend, name) - 1].parts, spec.camera).pixels);
  }
  CHECK(listed("beyond") == nullptr);
  CHECK(footprint(env, legend.objects[id_named(legend, "beyond") - 1].parts, spec.camera).pixels ==
        0.0);
}

TEST_CASE("COCO run-length encoding of a small image", "[truth]") {
  Image<std::uint32_t> image(3, 2, 0u);
  image.at(0, 1) = 7;  // column-major positions: (0,0)=0, (0,1)=1, (1,0)=2 ...
  image.at(1, 0) = 7;
  image.at(2, 0) = 7;
  image.at(2, 1) = 7;
  CHECK(coco_rle(image, 7) == std::vector<std::uint32_t>{1, 2, 1, 2});
  CHECK(coco_rle(image, 9) == std::vector<std::uint32_t>{6});
  image.at(0, 0) = 9;
  CHECK(coco_rle(image, 9) == std::vector<std::uint32_t>{0, 1, 5});
}

TEST_CASE("the camera's intrinsics and pose project a point as the renderer does", "[truth]") {
  FrameSpec spec = test::looking_north({10, -20, 30});
  const dvec3 to = glm::normalize(dvec3(1, 3, -0.4));
  const dvec3 right = glm::normalize(glm::cross(to, dvec3(0, 0, 1)));
  spec.camera.axes = dmat3(to, right, glm::cross(right, to));
  const nlohmann::json c = camera_truth_json(spec);
  // A world point through world_from_camera's inverse, then K.
  const dvec3 p(40, 80, 10);
  glm::dmat4 m(1.0);
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) m[col][r] = c.at("world_from_camera").at(r).at(col);
  const glm::dvec4 q = glm::inverse(m) * glm::dvec4(p, 1.0);
  const double x = c.at("fx").get<double>() * q.x / q.z + c.at("cx").get<double>();
  const double y = c.at("fy").get<double>() * q.y / q.z + c.at("cy").get<double>();
  // The renderer's projection (view.hpp): x = (v/u / tan_h + 1) w/2, y = (1 − w/u / tan_v) h/2.
  const dvec3 d = p - spec.camera.position;
  const double u = glm::dot(spec.camera.axes[0], d), v = glm::dot(spec.camera.axes[1], d),
               w = glm::dot(spec.camera.axes[2], d);
  CHECK(x == Approx((v / u / spec.camera.tan_half_h + 1.0) * 160.0).epsilon(1e-12));
  CHECK(y == Approx((1.0 - w / u / spec.camera.tan_half_v) * 120.0).epsilon(1e-12));
}
