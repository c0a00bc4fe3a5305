// The failure catalog: each folder tests/cases/<case>/ with an expected.toml holds a
// scene, a flight path and the verdict the cross-check must reach on it — which method
// is wrong, where (the object pair charged), and by how much (bounds on the measured
// figures) — for point-sampled visibility (one ray per element centre) and for the
// anti-aliased frames users get (Embree supersampled). Every case also must not crash
// and must produce no NaN.
//
// expected.toml:
//   [verdict]
//   summary = "..."                       # what the case shows
//   wrong   = "scan_line"                 # scan_line | ray_casting | both | neither
//   where   = { scan = "pole", ray = "hall" }   # optional: the pair charged most
//   [expect]                              # bounds { min = , max = } on figures:
//   agreement = { min = 0.99 }            #   the lowest per-frame agreement;
//   interior_disagreement = { max = 0 }   #   counts summed over the frames
//   [antialiased]                         # required: the anti-aliased frames against
//   supersample = 4                       #   Embree at N×N rays per element
//   wrong = "neither"                     #   (compare_antialiased: largest-coverage face
//   expect = { ... }                      #   against the rays' majority face); figures
//                                         #   as above plus tone_rmse, tone_max and
//                                         #   tone_outlier_fraction (|Δ| > 8 levels) of
//                                         #   the tone image against the rays' mean tone
//   [[simpler_priority]]                  # optional, any number: the same, rendered with a simpler
//   priority_tree = false                 #   priority: with or without the separating-
//   resolve_depth = false                 #   plane tree (false: centroid distance alone),
//   wrong = "scan_line"                   #   and without depth resolution (optional, the
//   where = { ... }                       #   default; true keeps it): the failure the
//   expect = { ... }                      #   renderer's full priority removes, measured
//                                         #   before and after
//   [flicker]                             # optional (sub-pixel cases): flicker.hpp
//   supersample = 4                       #   N of the supersampled ray cast
//   reference = 12                        #   N of the reference
//   flickering = "ray,scan_line_point"    #   methods that flicker and methods that are
//   steady = "supersampled"               #   steady (see check_flicker_verdict), of
//   ray_blink_fraction = { min = 0.01 }   #   scan_line_point, scan_line_antialiased, ray,
//                                         #   supersampled; bounds on their
//                                         #   {flicker,blink_fraction}
//   [unanchored]                          # optional (far cases): the same casts with the
//   agreement = { max = 0.99 }            #   Embree scene about the ENU origin
//
// Bounds are set from the measured figure with a margin, stated in each expected.toml:
// a count's max is the larger of 2× and +20 elements over the measured count, a
// count's min the smaller of ½× and −20 (not below 1 where the verdict needs one), an
// agreement's min leaves the larger of 2× and +20 elements per frame of the measured
// disagreement; tone figures get the larger of 2× and +0.5 levels (+0.01 for the
// outlier fraction). The catalog test prints every figure it measures.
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
#include "raycast/flicker.hpp"
#include "raycast/raycast.hpp"
#include "raycast/visibility_compare.hpp"
#include "scan/scan.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

const std::vector<std::string> catalog = {"pole-through-roof",
                                          "sunk-building",
                                          "ridge-hides-hall",
                                          "tower-behind-hill-on-pad",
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
                                          "nonconvex-mesh",
                                          "hipped-footprints",
                                          "hill-before-plain",
                                          "pit-in-plateau",
                                          "pit-and-mound"};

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
  std::size_t frames = 0;
  /// With a supersampled cast: the anti-aliased frames against it.
  Comparison aa_total;
  double aa_lowest = 1.0;
  ToneDifference tones;
};

/// Every frame through both methods, with the renderer's priority choices as given;
/// with `supersample` > 0 also the anti-aliased frames against N×N rays per element.
Measured measure(const Environment& env, const std::vector<FrameSpec>& specs,
                 const RayCaster& caster, bool resolve_depth, bool priority_tree,
                 int supersample = 0) {
  Measured m;
  ToneCache tone_cache(env);
  for (FrameSpec spec : specs) {
    spec.render.resolve_depth = resolve_depth;
    spec.render.priority_tree = priority_tree;
    spec.render.antialias = true;
    const RenderedFrame frame = render_frame(env, spec, tone_cache, true);
    const Visibility seen = caster.cast(spec.camera);
    REQUIRE_FALSE(has_nan(frame.tones.tone));
    REQUIRE_FALSE(has_nan(frame.tones.depth));
    REQUIRE_FALSE(has_nan(seen.depth));
    const Comparison c = compare_visibility(env, frame.visible, frame.visible_depth, seen);
    m.lowest = std::min(m.lowest, c.agreement);
    accumulate(m.total, c);
    ++m.frames;
    if (supersample > 0) {
      const SampleTones tones = sample_tones(env, spec);
      const Supersampled rays = caster.cast_supersampled(spec.camera, supersample, &tones);
      REQUIRE_FALSE(has_nan(rays.depth));
      const Comparison a = compare_antialiased(env, frame.tones.face, frame.tones.depth, rays);
      m.aa_lowest = std::min(m.aa_lowest, a.agreement);
      accumulate(m.aa_total, a);
      accumulate(m.tones, compare_tones(frame.tones.tone, rays.tone));
    }
  }
  return m;
}

/// The scan-line tone images of every frame, point-sampled or anti-aliased.
std::vector<ToneImage> scan_tones(const Environment& env, const std::vector<FrameSpec>& specs,
                                  bool antialias) {
  std::vector<ToneImage> out;
  for (FrameSpec spec : specs) {
    spec.render.antialias = antialias;
    out.push_back(render_frame(env, spec).tones.tone);
    REQUIRE_FALSE(has_nan(out.back()));
  }
  return out;
}

void print_figures(const std::string& label, const Measured& m) {
  const Comparison& t = m.total;
  std::printf(
      "%-40s agreement %.6f edge %zu interior %zu (scan-line wrong %zu, ray casting wrong %zu) "
      "coplanar %zu holes scan %zu ray %zu elements %zu frames %zu\n",
      label.c_str(), m.lowest, t.edge_disagreement, t.interior_disagreement, t.scan_line_wrong,
      t.ray_casting_wrong, t.coplanar, t.scan_line_holes, t.ray_casting_holes, t.pixels, m.frames);
}

void print_antialiased(const std::string& label, const Measured& m, int n) {
  const Comparison& t = m.aa_total;
  std::printf(
      "%-40s anti-aliased against %dx%d rays: agreement %.6f edge %zu interior %zu (scan-line "
      "wrong %zu, ray casting wrong %zu) coplanar %zu holes scan %zu ray %zu; tone RMSE %.4f max "
      "%.3f outliers %.6f elements %zu frames %zu\n",
      label.c_str(), n, n, m.aa_lowest, t.edge_disagreement, t.interior_disagreement,
      t.scan_line_wrong, t.ray_casting_wrong, t.coplanar, t.scan_line_holes, t.ray_casting_holes,
      m.tones.rmse(), m.tones.max_abs, m.tones.outlier_fraction(), t.pixels, m.frames);
}

/// Checks `wrong` and `where` of a verdict table against the measured figures. A method
/// is wrong where the comparison judges it so (interior disagreement, coplanar layers
/// for ray casting) and, with `holes_judged`, where it leaves isolated holes. The
/// anti-aliased comparison does not judge holes: there a face of sub-element size can
/// hold the largest coverage of an element in one method and only a minority of the
/// rays in the other, which the hole test cannot tell from a hole; their counts are
/// bounded instead.
void check_verdict(const TomlTable& verdict, const Comparison& total, const Environment& env,
                   const std::string& name, bool holes_judged = true) {
  (void)verdict.string_or("summary", "");
  const std::string wrong = verdict.string("wrong");
  INFO(name << ": verdict " << wrong);
  const bool scan_wrong = total.scan_line_wrong > 0 || (holes_judged && total.scan_line_holes > 0);
  const bool ray_wrong = total.ray_casting_wrong > 0 || total.coplanar > 0 ||
                         (holes_judged && total.ray_casting_holes > 0);
  if (wrong == "scan_line") {
    CHECK(scan_wrong);
    CHECK_FALSE(ray_wrong);
  } else if (wrong == "ray_casting") {
    CHECK(ray_wrong);
    CHECK_FALSE(scan_wrong);
  } else if (wrong == "both") {
    CHECK(scan_wrong);
    CHECK(ray_wrong);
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
    // An object's parts (name#2, ...; the terrain's tiles) go by the object's name.
    auto base = [](const std::string& n) { return n.substr(0, n.find('#')); };
    CHECK(base(object_name(env, total.pairs.front().scan_object)) == scan);
    CHECK(base(object_name(env, total.pairs.front().ray_object)) == ray);
  }
}

/// The flicker verdict: every `flickering` method's blink fraction is above zero and at
/// least ten times the largest `steady` method's, and every steady method blinks on
/// fewer than one static element in a thousand.
void check_flicker_verdict(const TomlTable& flicker, const std::map<std::string, Flicker>& by_name,
                           const std::string& name) {
  auto names = [&](const char* key) {
    std::vector<std::string> out;
    const std::string list = flicker.string(key);  // method names separated by commas
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t end = std::min(list.find(',', start), list.size());
      const std::string method = list.substr(start, end - start);
      INFO(name << ": flicker." << key << " names " << method);
      REQUIRE(by_name.count(method) == 1);
      out.push_back(method);
      start = end + 1;
    }
    return out;
  };
  const std::vector<std::string> flickering = names("flickering"), steady = names("steady");
  double steady_most = 0.0;
  for (const std::string& method : steady) {
    const double b = by_name.at(method).blink_fraction;
    INFO(name << ": " << method << " is steady: blink fraction " << b);
    CHECK(b < 1e-3);
    steady_most = std::max(steady_most, b);
  }
  for (const std::string& method : flickering) {
    const double b = by_name.at(method).blink_fraction;
    INFO(name << ": " << method << " flickers: blink fraction " << b << ", steady at most "
              << steady_most);
    CHECK(b > 0.0);
    CHECK(b >= 10.0 * steady_most);
  }
}

void check_case(const std::string& name) {
  const auto dir = test::source_dir() / "tests/cases" / name;
  const FlightPath path = read_flight_path(dir / "flight.toml");
  const Environment env = compile_scene(path.scene);
  const TomlTable expected = read_toml_file(dir / "expected.toml");
  const RayCaster caster(env);
  const std::vector<FrameSpec> specs = frame_specs(path, env);

  // The renderer as it runs: priority list, with depth resolution where it cannot order;
  // point-sampled visibility against one ray per element, anti-aliased against N×N.
  const TomlTable antialiased = expected.table("antialiased");
  const int n = static_cast<int>(antialiased.integer("supersample", {2, 16}));
  const Measured m = measure(env, specs, caster, true, true, n);
  print_figures(name, m);
  print_antialiased(name, m, n);
  const TomlTable verdict = expected.table("verdict");
  check_verdict(verdict, m.total, env, name);
  verdict.finish();
  check_bounds(expected.table("expect"), figures_of(m.total, m.lowest), name);
  check_verdict(antialiased, m.aa_total, env, name + " (anti-aliased)", false);
  std::map<std::string, double> aa_figures = figures_of(m.aa_total, m.aa_lowest);
  aa_figures["tone_rmse"] = m.tones.rmse();
  aa_figures["tone_max"] = m.tones.max_abs;
  aa_figures["tone_outlier_fraction"] = m.tones.outlier_fraction();
  check_bounds(antialiased.table("expect"), aa_figures, name + " (anti-aliased)");
  antialiased.finish();

  // A simpler priority (no depth resolution; optionally no separating-plane tree): the
  // failure the case is built for, which the renderer's full priority removes.
  for (const TomlTable& before : expected.tables("simpler_priority")) {
    const bool tree = before.boolean("priority_tree");
    const bool depth = before.boolean_or("resolve_depth", false);
    const Measured b = measure(env, specs, caster, depth, tree);
    const std::string label =
        name + (tree ? " (tree" : " (centroids") + (depth ? ", depth)" : ", no depth)");
    print_figures(label, b);
    check_verdict(before, b.total, env, label);
    check_bounds(before.table("expect"), figures_of(b.total, b.lowest), label);
    before.finish();
  }

  if (const auto flicker = expected.optional_table("flicker")) {
    const int ns = static_cast<int>(flicker->integer("supersample", {1, 16}));
    const int r = static_cast<int>(flicker->integer("reference", {2, 32}));
    std::vector<ToneImage> ray1, rayn, reference;
    for (const FrameSpec& spec : specs) {
      const SampleTones tones = sample_tones(env, spec);
      ray1.push_back(caster.cast_supersampled(spec.camera, 1, &tones).tone);
      rayn.push_back(caster.cast_supersampled(spec.camera, ns, &tones).tone);
      reference.push_back(caster.cast_supersampled(spec.camera, r, &tones).tone);
      REQUIRE_FALSE(has_nan(rayn.back()));
    }
    const std::map<std::string, Flicker> by_name = {
        {"scan_line_point", measure_flicker(scan_tones(env, specs, false), reference)},
        {"scan_line_antialiased", measure_flicker(scan_tones(env, specs, true), reference)},
        {"ray", measure_flicker(ray1, reference)},
        {"supersampled", measure_flicker(rayn, reference)}};
    std::map<std::string, double> figures;
    std::printf(
        "%-24s flicker (tone levels) / blink fraction over %zu static elements "
        "(reference %dx%d, supersampled %dx%d):",
        name.c_str(), by_name.at("ray").static_elements, r, r, ns, ns);
    for (const auto& [method, f] : by_name) {
      std::printf(" %s %.6f / %.7f", method.c_str(), f.flicker, f.blink_fraction);
      figures[method + "_flicker"] = f.flicker;
      figures[method + "_blink_fraction"] = f.blink_fraction;
    }
    std::printf("\n");
    check_flicker_verdict(*flicker, by_name, name);
    check_bounds(*flicker, figures, name);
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
        "wrong %zu) coplanar %zu holes scan %zu ray %zu elements %zu frames %zu\n",
        name.c_str(), raw_lowest, raw_total.edge_disagreement, raw_total.interior_disagreement,
        raw_total.scan_line_wrong, raw_total.ray_casting_wrong, raw_total.coplanar,
        raw_total.scan_line_holes, raw_total.ray_casting_holes, raw_total.pixels, specs.size());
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
CATALOG_CASE("ridge-hides-hall")
CATALOG_CASE("tower-behind-hill-on-pad")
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
CATALOG_CASE("hipped-footprints")
CATALOG_CASE("hill-before-plain")
CATALOG_CASE("pit-in-plateau")
CATALOG_CASE("pit-and-mound")

TEST_CASE(
    "the city's streets show where ray casting sees them: none is cut to another tile's plane",
    "[catalog]") {
  // A street standing on planar ground is drawn cut to the ground's plane. The city's
  // tiles lie on planes a little apart, so a street part over several tiles, cut to the
  // plane of the one tile that may hide it, lost its stretch over a lower tile (21
  // elements of frames 1 and 60 showed the terrain where the rays see the street).
  const FlightPath path =
      read_flight_path(test::source_dir() / "flightpaths/city-block-approach.toml");
  const Environment env = compile_scene(path.scene);
  const RayCaster caster(env);
  ToneCache tone_cache(env);
  std::size_t street_over_terrain = 0, disagreeing = 0;
  for (const int n : {1, 60}) {
    FrameSpec spec = frame_spec(path, env, n);
    spec.render.antialias = false;
    const RenderedFrame frame = render_frame(env, spec, tone_cache, true);
    const Comparison c =
        compare_visibility(env, frame.visible, frame.visible_depth, caster.cast(spec.camera));
    for (const ObjectPair& p : c.pairs) {
      const std::string ray = object_name(env, p.ray_object),
                        scan = object_name(env, p.scan_object);
      disagreeing += p.total();
      if (ray.rfind("street-", 0) == 0 && scan.rfind("terrain", 0) == 0)
        street_over_terrain += p.total();
    }
  }
  CHECK(disagreeing > 0);  // the comparison is live: some edges differ
  CHECK(street_over_terrain == 0);
}
