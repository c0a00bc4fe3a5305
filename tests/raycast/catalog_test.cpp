// The failure catalog: each folder tests/cases/<case>/ with an expected.toml holds a
// scene, a flight path and the verdict the cross-check must reach on it — which method
// is wrong, where (the object pair charged), and by how much (bounds on the measured
// figures). Every case also must not crash and must produce no NaN.
//
// expected.toml:
//   [verdict]
//   summary = "..."                       # what the case shows
//   wrong   = "scan_line"                 # scan_line | ray_casting | both | neither
//   where   = { scan = "pole", ray = "hall" }   # optional: the pair charged most
//   [expect]                              # bounds { min = , max = } on figures:
//   agreement = { min = 0.99 }            #   the lowest per-frame agreement;
//   interior_disagreement = { max = 0 }   #   counts summed over the frames
//   [simpler_priority]                    # optional: the same, rendered with a simpler
//   priority_tree = false                 #   priority: with or without the separating-
//   resolve_depth = false                 #   plane tree (false: centroid distance alone),
//   wrong = "scan_line"                   #   and without depth resolution (optional, the
//   where = { ... }                       #   default; true keeps it): the failure the
//   expect = { ... }                      #   renderer's full priority removes, measured
//                                         #   before and after
//   [flicker]                             # optional (sub-pixel cases): flicker.hpp
//   supersample = 4                       #   N of the supersampled ray cast
//   reference = 12                        #   N of the reference
//   ray_blink_fraction = { min = 0.01 }   #   bounds on {scan_line,ray,supersampled}_
//                                         #   {flicker,blink_fraction}
//   [unanchored]                          # optional (far cases): the same casts with the
//   agreement = { max = 0.99 }            #   Embree scene about the ENU origin
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "../test_util.hpp"
#include "app/pipeline.hpp"
#include "core/toml_reader.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "raycast/compare.hpp"
#include "raycast/flicker.hpp"
#include "raycast/raycast.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

const std::vector<std::string> catalog = {"pole-through-roof",
                                          "sunk-building",
                                          "three-beams",
                                          "long-road-tall-building",
                                          "camera-inside-cluster",
                                          "coplanar-decals",
                                          "subpixel-scaffolding",
                                          "shared-edges",
                                          "far-from-origin",
                                          "eye-plane",
                                          "edge-on",
                                          "narrow-fov",
                                          "wide-fov",
                                          "nonconvex-mesh"};

bool has_nan(const Image<float>& img) {
  for (float v : img.pixels)
    if (std::isnan(v)) return true;
  return false;
}

/// Checks every `{ min, max }` bound of `table` against `figures`; unknown names fail.
void check_bounds(const TomlTable& table, const std::map<std::string, double>& figures,
                  const std::string& case_name) {
  for (const auto& [name, value] : figures) {
    const auto bound = table.optional_table(name);
    if (!bound) continue;
    const double lo = bound->number_or("min", -INFINITY), hi = bound->number_or("max", INFINITY);
    bound->finish();
    INFO(case_name << ": " << name << " = " << value << ", expected in [" << lo << ", " << hi
                   << "]");
    CHECK(value >= lo);
    CHECK(value <= hi);
  }
  table.finish();
}

std::map<std::string, double> figures_of(const Comparison& total, double lowest_agreement) {
  return {{"agreement", lowest_agreement},
          {"edge_disagreement", static_cast<double>(total.edge_disagreement)},
          {"interior_disagreement", static_cast<double>(total.interior_disagreement)},
          {"scan_line_wrong", static_cast<double>(total.scan_line_wrong)},
          {"ray_casting_wrong", static_cast<double>(total.ray_casting_wrong)},
          {"coplanar", static_cast<double>(total.coplanar)},
          {"scan_line_holes", static_cast<double>(total.scan_line_holes)},
          {"ray_casting_holes", static_cast<double>(total.ray_casting_holes)}};
}

SampleTones sample_tones(const Environment& env, const FrameSpec& spec) {
  return {face_tones(env, spec.conditions), static_cast<float>(spec.conditions.sky_tone),
          spec.conditions.fog};
}

struct Measured {
  Comparison total;
  double lowest = 1.0;
  std::vector<ToneImage> scan_tones;
};

/// Every frame through both methods, with the renderer's priority choices as given.
Measured measure(const Environment& env, const std::vector<FrameSpec>& specs,
                 const RayCaster& caster, bool resolve_depth, bool priority_tree) {
  Measured m;
  ToneCache tone_cache(env);
  for (FrameSpec spec : specs) {
    spec.render.resolve_depth = resolve_depth;
    spec.render.priority_tree = priority_tree;
    const RenderedFrame frame = render_frame(env, spec, tone_cache, true);
    const Visibility seen = caster.cast(spec.camera);
    REQUIRE_FALSE(has_nan(frame.tones.tone));
    REQUIRE_FALSE(has_nan(frame.tones.depth));
    REQUIRE_FALSE(has_nan(seen.depth));
    const Comparison c = compare_visibility(env, frame.visible, frame.visible_depth, seen);
    m.lowest = std::min(m.lowest, c.agreement);
    accumulate(m.total, c);
    m.scan_tones.push_back(frame.tones.tone);
  }
  return m;
}

void print_figures(const std::string& label, const Measured& m) {
  const Comparison& t = m.total;
  std::printf(
      "%-40s agreement %.6f edge %zu interior %zu (scan-line wrong %zu, ray casting wrong %zu) "
      "coplanar %zu holes scan %zu ray %zu\n",
      label.c_str(), m.lowest, t.edge_disagreement, t.interior_disagreement, t.scan_line_wrong,
      t.ray_casting_wrong, t.coplanar, t.scan_line_holes, t.ray_casting_holes);
}

/// Checks `wrong` and `where` of a verdict table against the measured figures.
void check_verdict(const TomlTable& verdict, const Measured& m, const Environment& env,
                   const std::string& name, bool flickers) {
  const Comparison& total = m.total;
  (void)verdict.string_or("summary", "");
  const std::string wrong = verdict.string("wrong");
  INFO(name << ": verdict " << wrong);
  const bool scan_wrong = total.scan_line_wrong > 0 || total.scan_line_holes > 0;
  const bool ray_wrong =
      total.ray_casting_wrong > 0 || total.coplanar > 0 || total.ray_casting_holes > 0;
  if (wrong == "scan_line") {
    CHECK(scan_wrong);
    CHECK_FALSE(ray_wrong);
  } else if (wrong == "ray_casting") {
    CHECK(ray_wrong);
    CHECK_FALSE(scan_wrong);
  } else if (wrong == "both") {
    CHECK(((scan_wrong && ray_wrong) || flickers));
  } else if (wrong == "neither") {
    CHECK_FALSE(scan_wrong);
    CHECK_FALSE(ray_wrong);
  } else {
    FAIL(name << ": verdict.wrong must be scan_line, ray_casting, both or neither");
  }
  if (const auto where = verdict.optional_table("where")) {
    const std::string scan = where->string("scan"), ray = where->string("ray");
    where->finish();
    REQUIRE_FALSE(total.pairs.empty());
    CHECK(object_name(env, total.pairs.front().scan_object) == scan);
    CHECK(object_name(env, total.pairs.front().ray_object) == ray);
  }
}

void check_case(const std::string& name) {
  const auto dir = test::source_dir() / "tests/cases" / name;
  const FlightPath path = read_flight_path(dir / "flight.toml");
  const Environment env = compile_scene(path.scene);
  const TomlTable expected = read_toml_file(dir / "expected.toml");
  const RayCaster caster(env);
  const std::vector<FrameSpec> specs = frame_specs(path, env);
  const bool flickers = expected.has("flicker");

  // The renderer as it runs: priority list, with depth resolution where it cannot order.
  const Measured m = measure(env, specs, caster, true, true);
  print_figures(name, m);
  const TomlTable verdict = expected.table("verdict");
  check_verdict(verdict, m, env, name, flickers);
  verdict.finish();
  check_bounds(expected.table("expect"), figures_of(m.total, m.lowest), name);
  const std::vector<ToneImage>& scan_tones = m.scan_tones;

  // A simpler priority (no depth resolution; optionally no separating-plane tree): the
  // failure the case is built for, which the renderer's full priority removes.
  if (const auto before = expected.optional_table("simpler_priority")) {
    const bool tree = before->boolean("priority_tree");
    const bool depth = before->boolean_or("resolve_depth", false);
    const Measured b = measure(env, specs, caster, depth, tree);
    const std::string label =
        name + (tree ? " (tree" : " (centroids") + (depth ? ", depth)" : ", no depth)");
    print_figures(label, b);
    check_verdict(*before, b, env, label, flickers);
    check_bounds(before->table("expect"), figures_of(b.total, b.lowest), label);
    before->finish();
  }

  if (const auto flicker = expected.optional_table("flicker")) {
    const int n = static_cast<int>(flicker->integer("supersample", {1, 16}));
    const int r = static_cast<int>(flicker->integer("reference", {2, 32}));
    std::vector<ToneImage> ray1, rayn, reference;
    for (const FrameSpec& spec : specs) {
      const SampleTones tones = sample_tones(env, spec);
      ray1.push_back(caster.cast_supersampled(spec.camera, 1, &tones).tone);
      rayn.push_back(caster.cast_supersampled(spec.camera, n, &tones).tone);
      reference.push_back(caster.cast_supersampled(spec.camera, r, &tones).tone);
      REQUIRE_FALSE(has_nan(rayn.back()));
    }
    const Flicker fs = measure_flicker(scan_tones, reference);
    const Flicker f1 = measure_flicker(ray1, reference);
    const Flicker fn = measure_flicker(rayn, reference);
    std::printf(
        "%-24s flicker (tone levels) / blink fraction over %zu static elements: scan-line %.4f / "
        "%.5f, "
        "ray 1x1 %.4f / %.5f, ray %dx%d %.4f / %.5f (reference %dx%d)\n",
        name.c_str(), f1.static_elements, fs.flicker, fs.blink_fraction, f1.flicker,
        f1.blink_fraction, n, n, fn.flicker, fn.blink_fraction, r, r);
    check_bounds(*flicker,
                 {{"scan_line_flicker", fs.flicker},
                  {"scan_line_blink_fraction", fs.blink_fraction},
                  {"ray_flicker", f1.flicker},
                  {"ray_blink_fraction", f1.blink_fraction},
                  {"supersampled_flicker", fn.flicker},
                  {"supersampled_blink_fraction", fn.blink_fraction}},
                 name);
  }

  if (const auto unanchored = expected.optional_table("unanchored")) {
    // The same casts with the Embree scene in raw ENU floats about the scene origin.
    const RayCaster raw(env, dvec3(0.0));
    ToneCache tone_cache(env);
    Comparison raw_total;
    double raw_lowest = 1.0;
    for (const FrameSpec& spec : specs) {
      const RenderedFrame frame = render_frame(env, spec, tone_cache, true);
      const Comparison c =
          compare_visibility(env, frame.visible, frame.visible_depth, raw.cast(spec.camera));
      raw_lowest = std::min(raw_lowest, c.agreement);
      accumulate(raw_total, c);
    }
    std::printf(
        "%-24s unanchored: agreement %.6f edge %zu interior %zu (scan-line wrong %zu, ray casting "
        "wrong %zu) coplanar %zu\n",
        name.c_str(), raw_lowest, raw_total.edge_disagreement, raw_total.interior_disagreement,
        raw_total.scan_line_wrong, raw_total.ray_casting_wrong, raw_total.coplanar);
    check_bounds(*unanchored, figures_of(raw_total, raw_lowest), name + " (unanchored)");
  }
  expected.finish();
}

}  // namespace

TEST_CASE("every case folder with an expected verdict is in the catalog", "[catalog]") {
  std::set<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() / "tests/cases"))
    if (std::filesystem::exists(entry.path() / "expected.toml"))
      found.insert(entry.path().filename().string());
  CHECK(found == std::set<std::string>(catalog.begin(), catalog.end()));
}

TEST_CASE("three-beams: no order of the whole beams is right", "[catalog]") {
  // The priority list with the beams in each of the six orders (then the terrain), drawn
  // as it stands: every order puts some beam over one that lies on top of it.
  const FlightPath path =
      read_flight_path(test::source_dir() / "tests/cases/three-beams/flight.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster caster(env);
  std::vector<std::uint32_t> beams;
  for (std::uint32_t o = 0; o < env.objects.size(); ++o)
    if (env.objects[o].layer == Layer::solid) beams.push_back(o);
  REQUIRE(beams.size() == 3);
  std::vector<Comparison> totals(6);
  for (const FrameSpec& spec : frame_specs(path, env)) {
    ViewOptions options;
    options.resolve_depth = false;
    const View listed = build_view(env, face_tones(env, spec.conditions), spec.camera, options);
    const Visibility seen = caster.cast(spec.camera);
    std::vector<std::uint32_t> order = beams;
    for (Comparison& total : totals) {
      View view;
      for (std::size_t k = 0; k <= order.size(); ++k) {  // the beams in `order`, then the rest
        PriorityUnit unit{static_cast<std::uint32_t>(view.polygons.size()), 0, false};
        for (const ProjectedPolygon& p : listed.polygons) {
          const bool in_place = k < order.size()
                                    ? p.object == order[k]
                                    : std::count(beams.begin(), beams.end(), p.object) == 0;
          if (!in_place) continue;
          view.polygons.push_back(p);
          ++unit.count;
        }
        view.units.push_back(unit);
      }
      REQUIRE(view.polygons.size() == listed.polygons.size());
      FaceIdImage face;
      DepthImage depth;
      point_visibility(assemble(view, spec.camera, false), view, spec.camera, face, depth);
      accumulate(total, compare_visibility(env, face, depth, seen));
      std::next_permutation(order.begin(), order.end());
    }
  }
  std::vector<std::uint32_t> order = beams;
  for (const Comparison& total : totals) {
    std::printf("three-beams in the order %s, %s, %s: interior %zu (scan-line wrong %zu)\n",
                env.objects[order[0]].name.c_str(), env.objects[order[1]].name.c_str(),
                env.objects[order[2]].name.c_str(), total.interior_disagreement,
                total.scan_line_wrong);
    INFO(env.objects[order[0]].name << " first, " << env.objects[order[1]].name << " second");
    CHECK(total.scan_line_wrong >= 20);  // measured: 32 to 278 over the 3 frames
    CHECK(total.ray_casting_wrong == 0);
    std::next_permutation(order.begin(), order.end());
  }
}

#define CATALOG_CASE(name) \
  TEST_CASE("catalog: " name, "[catalog]") { check_case(name); }

CATALOG_CASE("pole-through-roof")
CATALOG_CASE("sunk-building")
CATALOG_CASE("three-beams")
CATALOG_CASE("long-road-tall-building")
CATALOG_CASE("camera-inside-cluster")
CATALOG_CASE("coplanar-decals")
CATALOG_CASE("subpixel-scaffolding")
CATALOG_CASE("shared-edges")
CATALOG_CASE("far-from-origin")
CATALOG_CASE("eye-plane")
CATALOG_CASE("edge-on")
CATALOG_CASE("narrow-fov")
CATALOG_CASE("wide-fov")
CATALOG_CASE("nonconvex-mesh")
