// Priority units resolved by depth: the runs of the list the view stage hands to the
// scan stage as unordered, on two catalog scenes (tests/cases/) seen by their own
// cameras — three beams in cyclic overlap, and a house sunk into a hillside.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "../test_util.hpp"
#include "flight/flight_path.hpp"
#include "illuminate/illuminate.hpp"
#include "scene/scene.hpp"
#include "view/view.hpp"

using namespace aeoss;

namespace {

struct CaseView {
  Environment env;
  Camera camera;
};

/// The scene and the first frame's camera of a catalog case.
CaseView case_view(const std::string& name) {
  const FlightPath path =
      read_flight_path(test::source_dir() / "tests/cases" / name / "flight.toml");
  CaseView out{compile_scene(path.scene), {}};
  out.camera = frame_specs(path, out.env).front().camera;
  return out;
}

View view_of(const CaseView& c, bool resolve_depth) {
  ViewOptions options;
  options.resolve_depth = resolve_depth;
  return build_view(c.env, std::vector<float>(c.env.faces.size(), 100.0f), c.camera, options);
}

/// Names of the objects whose polygons a unit holds.
std::set<std::string> unit_objects(const Environment& env, const View& view,
                                   const PriorityUnit& u) {
  std::set<std::string> names;
  for (std::uint32_t p = u.first; p < u.first + u.count; ++p)
    names.insert(env.objects[view.polygons[p].object].name);
  return names;
}

std::vector<PriorityUnit> depth_units(const View& view) {
  std::vector<PriorityUnit> out;
  for (const PriorityUnit& u : view.units)
    if (u.by_depth) out.push_back(u);
  return out;
}

}  // namespace

TEST_CASE("three beams in cyclic overlap are one unit resolved by depth", "[view]") {
  const CaseView c = case_view("three-beams");
  // No plane splits one beam from the other two: the tree is a single leaf.
  REQUIRE(c.env.priority.size() == 1);
  CHECK(c.env.priority[0].is_leaf());
  CHECK(c.env.unseparated.empty());  // every pair is separable on its own

  const View view = view_of(c, true);
  const std::vector<PriorityUnit> units = depth_units(view);
  REQUIRE(units.size() == 1);
  CHECK(view.stats.depth_units == 1);
  CHECK(unit_objects(c.env, view, units[0]) ==
        std::set<std::string>{"beam-a", "beam-b", "beam-c"});  // the terrain stays apart

  const View trusted = view_of(c, false);
  CHECK(depth_units(trusted).empty());
  CHECK(trusted.polygons.size() == view.polygons.size());
}

TEST_CASE("a house sunk into a hillside is resolved by depth with the terrain", "[view]") {
  const CaseView c = case_view("sunk-building");
  const View view = view_of(c, true);
  // The house is in one unit resolved by depth, with the terrain tiles it stands in.
  int with_house = 0;
  for (const PriorityUnit& u : depth_units(view)) {
    std::set<std::string> names;
    for (const std::string& n : unit_objects(c.env, view, u))
      names.insert(n.substr(0, n.find('#')));
    if (!names.count("house")) continue;
    ++with_house;
    CHECK(names == std::set<std::string>{"house", "terrain"});
  }
  CHECK(with_house == 1);
  CHECK(depth_units(view_of(c, false)).empty());
}

TEST_CASE("missiles standing on a launch pad that spans terrain tiles go before the pad",
          "[view]") {
  // The fly-in's middle frame: the pad (a decal) lies over several tiles, so its place
  // in the list is before the first of them; the missiles on it, placed by their own
  // first tile, come later. They are moved up before the pad (no terrain between the
  // two places can hide them), so the pad and the terrain need no depth run.
  const FlightPath path =
      read_flight_path(test::source_dir() / "flightpaths/missile-complex-fly-in.toml");
  const Environment env = compile_scene(path.scene);
  const Camera camera = frame_spec(path, env, (path.frame_count + 1) / 2).camera;
  const View view = build_view(env, std::vector<float>(env.faces.size(), 100.0f), camera);
  auto base = [](const std::string& n) { return n.substr(0, n.find('#')); };
  for (const PriorityUnit& u : depth_units(view)) {
    std::set<std::string> names;
    for (const std::string& n : unit_objects(env, view, u)) names.insert(base(n));
    INFO("a depth unit holds the launch pad and a missile");
    CHECK(!(names.count("launch-pad") && names.count("missile")));
  }
  std::size_t first_pad = view.polygons.size(), last_missile = 0, missiles = 0;
  for (std::size_t p = 0; p < view.polygons.size(); ++p) {
    const std::string n = base(env.objects[view.polygons[p].object].name);
    if (n == "launch-pad") first_pad = std::min(first_pad, p);
    if (n == "missile") last_missile = p, ++missiles;
  }
  REQUIRE(missiles > 0);
  REQUIRE(first_pad < view.polygons.size());
  CHECK(last_missile < first_pad);
}
