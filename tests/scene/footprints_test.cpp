// Footprints through OGR and meshes through Assimp (geodata_test.cpp has the elevation
// models). Corners are checked against PROJ (the gdaltransform program) and GeographicLib.
#include <GeographicLib/LocalCartesian.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "../test_util.hpp"
#include "scene/scene.hpp"
#include "scene_checks.hpp"

using namespace aeoss;
using namespace aeoss::test;

namespace {

const std::filesystem::path valley = source_dir() / "terrain" / "valley-town";

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe);
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  REQUIRE(pclose(pipe) == 0);
  return out;
}

std::string flat_scene(const std::string& extra) {
  return "[scene]\nname = \"f\"\norigin = { lat = 46.5, lon = 7.5, height = 550.0 }\n"
         "[terrain]\nsize = { east = 4000.0, north = 4000.0 }\n"
         "tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }\n" +
         extra;
}

/// Objects whose name starts with `prefix` (a building and its parts).
std::vector<const Object*> objects(const Environment& env, const std::string& prefix) {
  std::vector<const Object*> out;
  for (const Object& o : env.objects)
    if (o.name.rfind(prefix, 0) == 0) out.push_back(&o);
  return out;
}

/// The objects' indices, for the checks of scene_checks.hpp.
std::vector<std::uint32_t> indices(const Environment& env, const std::vector<const Object*>& objs) {
  std::vector<std::uint32_t> out;
  for (const Object* o : objs) out.push_back(static_cast<std::uint32_t>(o - env.objects.data()));
  return out;
}

/// The distance from `p` to the nearest vertex of the objects (plan only).
double nearest(const Environment& env, const std::vector<const Object*>& objs, dvec2 p) {
  double best = 1e300;
  for (const Object* o : objs)
    for (std::uint32_t f = o->first_face; f < o->first_face + o->face_count; ++f)
      for (std::uint32_t v : env.faces[f].vertices)
        best = std::min(best, glm::length(dvec2(env.vertices[v]) - p));
  return best;
}

double max_z(const std::vector<const Object*>& objs, bool lowest = false) {
  double z = lowest ? 1e300 : -1e300;
  for (const Object* o : objs)
    z = lowest ? std::min(z, o->bounds_min.z) : std::max(z, o->bounds_max.z);
  return z;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A GeoJSON in UTM 32N (a named CRS), corners in metres about (X0, Y0), near the origin.
constexpr double X0 = 384900.0, Y0 = 5150700.0;
std::string utm_feature(int id, const std::string& props, const std::vector<dvec2>& ring,
                        const std::vector<dvec2>& hole = {}) {
  auto coords = [](const std::vector<dvec2>& r) {
    std::ostringstream s;
    s.precision(12);
    s << "[";
    for (std::size_t i = 0; i <= r.size(); ++i)
      s << (i ? "," : "") << "[" << X0 + r[i % r.size()].x << "," << Y0 + r[i % r.size()].y << "]";
    s << "]";
    return s.str();
  };
  std::ostringstream f;
  f << "{\"type\":\"Feature\",\"id\":" << id << ",\"properties\":{" << props
    << "},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[" << coords(ring);
  if (!hole.empty()) f << "," << coords(hole);
  f << "]}}";
  return f.str();
}

std::string collection(const std::vector<std::string>& features) {
  std::string s =
      "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":"
      "{\"name\":\"urn:ogc:def:crs:EPSG::32632\"}},\"features\":[";
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (i) s += ",";
    s += features[i];
  }
  return s + "]}\n";
}

std::vector<dvec2> rect(double x, double y, double l, double w) {
  return {{x, y}, {x + l, y}, {x + l, y + w}, {x, y + w}};
}

/// A flat scene whose buildings come from the shipped valley-town file `file` (copied
/// into `dir`), compiled.
Environment shipped_town(const std::filesystem::path& dir, const std::string& file) {
  std::filesystem::copy(valley / file, dir / file);
  write(dir / (file + ".toml"), flat_scene("[[buildings]]\nsource = \"" + file + "\"\n"));
  return compile_scene(dir / (file + ".toml"));
}

}  // namespace

TEST_CASE("footprint corners land where PROJ puts them, in any format", "[footprints]") {
  const auto dir = scratch_dir("footprints-corners");
  write(dir / "one.geojson", collection({utm_feature(7, "\"building\":\"house\",\"height\":\"9\"",
                                                     rect(20.0, 30.0, 14.0, 9.0))}));
  write(dir / "scene.toml", flat_scene("[[buildings]]\nsource = \"one.geojson\"\n"));
  const Environment env = compile_scene(dir / "scene.toml");
  const auto house = objects(env, "one:7");
  REQUIRE(house.size() == 1);
  // The corner (X0 + 34, Y0 + 39) through gdaltransform (PROJ) and GeographicLib.
  std::istringstream out(run("echo " + std::to_string(X0 + 34.0) + " " + std::to_string(Y0 + 39.0) +
                             " | gdaltransform -s_srs EPSG:32632 -t_srs EPSG:4326"));
  double lon = 0, lat = 0;
  out >> lon >> lat;
  const GeographicLib::LocalCartesian enu(46.5, 7.5, 550.0);
  double e, n, u;
  enu.Forward(lat, lon, 550.0, e, n, u);
  CHECK(nearest(env, house, {e, n}) < 1e-3);
  CHECK(max_z(house) == Approx(9.0).margin(1e-9));         // height to the top
  CHECK(max_z(house, true) == Approx(-0.2).margin(1e-9));  // the sink below ground

  // The same file as a shapefile and a GeoPackage in WGS84, through ogr2ogr.
  for (const std::string& format : {std::string("ESRI Shapefile"), std::string("GPKG")}) {
    const std::string name = format == "GPKG" ? "one.gpkg" : "one.shp";
    run("ogr2ogr -f \"" + format + "\" -t_srs EPSG:4326 " + (dir / name).string() + " " +
        (dir / "one.geojson").string());
    write(dir / "other.toml", flat_scene("[[buildings]]\nsource = \"" + name + "\"\n"));
    const Environment other = compile_scene(dir / "other.toml");
    REQUIRE(other.objects.size() == 2);
    CHECK(nearest(other, {&other.objects[1]}, {e, n}) < 1e-3);
    CHECK(other.objects[1].bounds_max.z == Approx(9.0).margin(1e-9));
  }
}

TEST_CASE("footprints: heights, roofs, non-convex outlines, holes and slopes", "[footprints]") {
  const auto dir = scratch_dir("footprints-shapes");
  const std::vector<dvec2> ell = {{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}};
  write(dir / "town.geojson",
        collection({
            utm_feature(
                1, "\"building\":\"house\",\"building:levels\":\"3\",\"roof:shape\":\"gabled\"",
                rect(0, 0, 12, 8)),
            utm_feature(2, "\"building\":\"house\",\"roof:shape\":\"hipped\"", rect(40, 0, 12, 8)),
            utm_feature(3, "\"building\":\"retail\",\"height\":\"5 m\"", ell),
            utm_feature(4, "\"building\":\"industrial\"", rect(100, 0, 30, 30),
                        rect(110, 10, 10, 10)),
            utm_feature(5, "\"building\":\"no\"", rect(200, 0, 10, 10)),
            utm_feature(6, "\"building\":\"yes\"", {{300, 0}, {310, 10}, {310, 0}, {300, 10}}),
            utm_feature(8, "\"building\":\"yes\"", {{400, 0}, {410, 0}, {410, 0}, {410, 10}}),
            utm_feature(9, "\"building\":\"yes\"", rect(500, 0, 10, 10), rect(520, 0, 4, 4)),
            utm_feature(71, "\"building\":\"house\",\"roof:shape\":\"hipped\"",
                        {{600, 0}, {616, 0}, {612, 9}, {603, 9}}),
            utm_feature(72, "\"building\":\"house\",\"roof:shape\":\"pyramidal\"",
                        {{700, 0}, {710, 0}, {714, 8}, {705, 14}, {696, 8}}),
            utm_feature(73, "\"building\":\"house\",\"roof:shape\":\"hipped\"",
                        {{800, 0}, {820, 0}, {820, 8}, {808, 8}, {808, 20}, {800, 20}}),
            utm_feature(74, "\"building\":\"house\",\"roof:shape\":\"gabled\"",
                        {{900, 0}, {916, 1}, {915, 9}, {901, 8}}),
            utm_feature(75, "\"building\":\"house\",\"roof:shape\":\"gabled\"",
                        {{950, 0}, {960, 0}, {964, 8}, {955, 14}, {946, 8}}),
            utm_feature(76, "\"building\":\"house\",\"roof:shape\":\"hipped\"",
                        rect(1000, 0, 30, 30), rect(1010, 10, 10, 10)),
            utm_feature(77, "\"building\":\"house\",\"roof:shape\":\"gabled\"",
                        {{1100, 0}, {1120, 0}, {1120, 8}, {1108, 8}, {1108, 20}, {1100, 20}}),
        }));
  write(dir / "scene.toml",
        flat_scene("[[buildings]]\nsource = \"town.geojson\"\nsink = 0.5\n"
                   "tone_table = [ { value = \"retail\", roof = { day_bright "
                   "= 77, day_dark = 2, night_bright = 3, night_dark = 4 } } ]\n"));
  const CompiledScene compiled = compile_scene_report(dir / "scene.toml");
  const Environment& env = compiled.env;
  // Gabled: 3 storeys of 3 m to the eaves, ridge 4 m wide x tan 30 above: 7 faces.
  const auto gabled = objects(env, "town:1");
  REQUIRE(gabled.size() == 1);
  CHECK(gabled[0]->face_count == 7);
  // (UTM's scale factor here, 0.9997, makes the footprint 0.03 % larger than its numbers.)
  CHECK(max_z(gabled) == Approx(9.0 + 4.0 * std::tan(30.0 * degrees)).margin(2e-3));
  // Hipped, default 6 m to the top: 9 faces.
  const auto hipped = objects(env, "town:2");
  REQUIRE(hipped.size() == 1);
  CHECK(hipped[0]->face_count == 9);
  CHECK(max_z(hipped) == Approx(6.0).margin(1e-9));
  // Hipped on a trapezoid, pyramidal on a pentagon: one convex solid each, walls and
  // one roof face per side, the top at the default 6 m. Gabled on a skewed quadrilateral
  // (74): 7 faces; on the pentagon (75): flat, in a note.
  for (const auto& [id, faces] :
       {std::pair{"town:71", 9u}, std::pair{"town:72", 11u}, std::pair{"town:74", 7u}}) {
    INFO(id);
    const auto roofed = objects(env, id);
    REQUIRE(roofed.size() == 1);
    CHECK(roofed[0]->face_count == faces);
    CHECK(max_z(roofed) == Approx(6.0).margin(1e-9));
  }
  // Hipped on an L with arms 8 m wide (73), from its straight skeleton: one convex part
  // under each of its six faces (floor, roof and the one wall on the outline; none where
  // parts meet), and every ridge 4 m in, so that each corner is at the sink, the eave or
  // the top.
  const auto ell_roof = objects(env, "town:73");
  CHECK(ell_roof.size() == 6);
  std::uint32_t ell_faces = 0;
  std::set<long> heights;
  for (const Object* o : ell_roof) {
    ell_faces += o->face_count;
    for (std::uint32_t f = o->first_face; f < o->first_face + o->face_count; ++f)
      for (std::uint32_t v : env.faces[f].vertices)
        heights.insert(std::lround((env.vertices[v].z - o->bounds_min.z) * 1e4));
  }
  CHECK(ell_faces == 6 * 3);
  // Watertight, to 10 micrometres: the faces' planes meet at nodes the projected L, a
  // micrometre off square, puts that far apart (1.7e-6 m in depth here).
  CHECK(closed_together(env, indices(env, ell_roof), 1e-5));
  REQUIRE(heights.size() == 3);
  // 6 m to the top, 4 m x tan 30 of it the roof (UTM's scale factor: 0.03 % off).
  CHECK(static_cast<double>(*std::next(heights.begin())) * 1e-4 ==
        Approx(6.5 - 4.0 * std::tan(30.0 * degrees)).margin(2e-3));
  CHECK(max_z(ell_roof) == Approx(6.0).margin(1e-9));
  // Hipped over a courtyard (76): a ring 10 m wide, its ridge 5 m in all round, from the
  // skeleton of the outline and its hole: four faces from the outside, four from the
  // courtyard, one part each.
  const auto yard_roof = objects(env, "town:76");
  CHECK(yard_roof.size() == 8);
  std::set<long> yard_heights;
  for (const Object* o : yard_roof)
    for (std::uint32_t f = o->first_face; f < o->first_face + o->face_count; ++f)
      for (std::uint32_t v : env.faces[f].vertices)
        yard_heights.insert(std::lround((env.vertices[v].z - o->bounds_min.z) * 1e4));
  REQUIRE(yard_heights.size() == 3);
  CHECK(static_cast<double>(*std::next(yard_heights.begin())) * 1e-4 ==
        Approx(6.5 - 5.0 * std::tan(30.0 * degrees)).margin(2e-3));
  CHECK(closed_together(env, indices(env, yard_roof), 1e-5));
  // Gabled on the same L (77): its two wing ends become gables, so four parts are left,
  // the gable walls rise to the ridge, and the parts still close together.
  const auto gabled_ell = objects(env, "town:77");
  CHECK(gabled_ell.size() == 4);
  CHECK(max_z(gabled_ell) == Approx(6.0).margin(1e-9));
  CHECK(closed_together(env, indices(env, gabled_ell), 1e-5));
  int gable_walls = 0;  // walls whose top reaches the ridge
  for (const Object* o : gabled_ell)
    for (std::uint32_t f = o->first_face; f < o->first_face + o->face_count; ++f) {
      const Face& face = env.faces[f];
      if (std::abs(face.normal.z) > 1e-6) continue;
      double top = -1e300;
      for (std::uint32_t v : face.vertices) top = std::max(top, env.vertices[v].z);
      gable_walls += std::abs(top - o->bounds_max.z) < 1e-6;
    }
  CHECK(gable_walls == 4);  // each gable in two halves, one per part beside it
  CHECK(objects(env, "town:75").size() == 1);
  CHECK(objects(env, "town:75")[0]->face_count == 7);  // a flat pentagonal prism
  bool noted = false;
  for (const std::string& n : compiled.report.notes)
    noted |= n.find(": 1 building got a flat roof for its pitched roof:shape") != std::string::npos;
  CHECK(noted);
  // The L: two convex parts, 5 m, in the retail tones.
  const auto ell_parts = objects(env, "town:3");
  CHECK(ell_parts.size() == 2);
  CHECK(closed_together(env, indices(env, ell_parts)));
  CHECK(max_z(ell_parts) == Approx(5.0).margin(1e-9));
  CHECK(env.faces[ell_parts[0]->first_face].tones.day_bright == 77.0f);
  // The courtyard: parts whose tops cover the outline less the hole (900 - 100 m2).
  const auto yard = objects(env, "town:4");
  CHECK(yard.size() >= 4);
  CHECK(closed_together(env, indices(env, yard)));  // walls on the outline and the hole only
  double roof_area = 0.0;
  for (const Object* o : yard)
    for (std::uint32_t f = o->first_face; f < o->first_face + o->face_count; ++f) {
      const Face& face = env.faces[f];
      if (face.normal.z < 0.99) continue;
      std::vector<dvec2> ring;
      for (std::uint32_t v : face.vertices) ring.emplace_back(env.vertices[v]);
      double a = 0;
      for (std::size_t i = 0; i < ring.size(); ++i)
        a += ring[i].x * ring[(i + 1) % ring.size()].y - ring[(i + 1) % ring.size()].x * ring[i].y;
      roof_area += a / 2;
    }
  CHECK(roof_area == Approx(800.0).epsilon(1e-3));  // UTM's scale factor aside
  // Not a building, and three bad features: one warning each, naming file and id.
  CHECK(objects(env, "town:5").empty());
  for (const auto& [id, what] :
       {std::pair{"6", "self-intersecting"}, std::pair{"8", "repeated corner"},
        std::pair{"9", "hole outside"}}) {
    std::string prefix = "town:";
    prefix += id;
    CHECK(objects(env, prefix).empty());
    bool found = false;
    for (const std::string& w : compiled.report.warnings)
      found |= w.find(std::string("town.geojson: feature ").append(id).append(": ")) !=
                   std::string::npos &&
               w.find(what) != std::string::npos && w.find("scene.toml:8:10") != std::string::npos;
    INFO(id);
    CHECK(found);
  }
}

TEST_CASE("a footprint with a point off the globe is skipped with a warning", "[footprints]") {
  const auto dir = scratch_dir("footprints-off-globe");
  // WGS84 degrees. Feature 2 has one corner at latitude 146.5 and feature 3 one at
  // longitude 187.5: neither has a place on the ellipsoid. Feature 1 is a good square.
  auto square = [](int id, double lat, double lon) {
    std::ostringstream f;
    f.precision(10);
    f << "{\"type\":\"Feature\",\"id\":" << id
      << ",\"properties\":{\"building\":\"yes\"},\"geometry\":{\"type\":\"Polygon\","
         "\"coordinates\":[[["
      << 7.5 << "," << 46.5 << "],[" << 7.5001 << "," << 46.5 << "],[" << lon << "," << lat << "],["
      << 7.5 << "," << 46.5001 << "],[" << 7.5 << "," << 46.5 << "]]]}}";
    return f.str();
  };
  write(dir / "town.geojson", "{\"type\":\"FeatureCollection\",\"features\":[" +
                                  square(1, 46.5001, 7.5001) + "," + square(2, 146.5, 7.5001) +
                                  "," + square(3, 46.5001, 187.5) + "]}");
  write(dir / "scene.toml", flat_scene("[[buildings]]\nsource = \"town.geojson\"\n"));
  const CompiledScene compiled = compile_scene_report(dir / "scene.toml");
  CHECK(objects(compiled.env, "town:1").size() == 1);
  for (const char* id : {"2", "3"}) {
    INFO(id);
    CHECK(objects(compiled.env, std::string("town:") + id).empty());
    bool found = false;
    for (const std::string& w : compiled.report.warnings)
      found |= w.find(std::string("town.geojson: feature ") + id +
                      ": a point outside longitude -180 to 180 or latitude -90 to 90 degrees") !=
               std::string::npos;
    CHECK(found);
  }
}

TEST_CASE("a building stands on its lowest ground point", "[footprints]") {
  const auto dir = scratch_dir("footprints-slope");
  // Ground rising 0.1 m per metre east, the grid centred on the origin.
  std::ostringstream g;
  g << "ncols 41\nnrows 41\nxllcenter -200\nyllcenter -200\ncellsize 10\n";
  for (int r = 0; r < 41; ++r) {
    for (int c = 0; c < 41; ++c) g << (c ? " " : "") << 0.1 * (-200 + 10 * c);
    g << "\n";
  }
  write(dir / "ground.asc", g.str());
  write(dir / "b.geojson",
        collection({utm_feature(1, "\"building\":\"yes\",\"height\":\"8\"", rect(10, 0, 20, 10))}));
  write(dir / "scene.toml",
        "[scene]\nname = \"s\"\norigin = { lat = 46.5, lon = 7.5, height = 550.0 }\n"
        "[terrain]\ngrid = \"ground.asc\"\n"
        "tones = { day_bright = 1, day_dark = 2, night_bright = 3, night_dark = 4 }\n"
        "[[buildings]]\nsource = \"b.geojson\"\n");
  const Environment env = compile_scene(dir / "scene.toml");
  const auto b = objects(env, "b:1");
  REQUIRE(b.size() == 1);
  const double west = b[0]->bounds_min.x;  // the footprint's lowest point is its west side
  CHECK(b[0]->bounds_min.z == Approx(0.1 * west - 0.2).margin(0.02));
  CHECK(b[0]->bounds_max.z == Approx(0.1 * west + 8.0).margin(0.02));
}

TEST_CASE("the shipped OSM and GeoJSON towns are the same town", "[footprints]") {
  const auto dir = scratch_dir("footprints-osm");
  const Environment a = shipped_town(dir, "town.geojson");
  const Environment b = shipped_town(dir, "town.osm");
  CHECK(a.objects.size() > 300);
  CHECK(a.objects.size() == b.objects.size());
  CHECK(a.faces.size() == b.faces.size());
  double worst = 0.0;
  dvec3 sa(0.0), sb(0.0);
  for (const dvec3& v : a.vertices) sa += v;
  for (const dvec3& v : b.vertices) sb += v;
  worst = glm::length(sa / double(a.vertices.size()) - sb / double(b.vertices.size()));
  CHECK(worst < 0.01);
}

TEST_CASE("the shipped OSM PBF town is the OSM XML town", "[footprints]") {
  // The same nodes, ways and relations in the two encodings: the same buildings and
  // roads, vertex for vertex. The PBF holds the XML's coordinates exactly (at 10
  // nanodegrees: its eight decimals), but GDAL's OSM reader keeps nodes at 1e-7 degrees
  // and takes the eighth decimal of the two encodings to neighbouring steps (46.49594085
  // becomes 46.4959408 from the XML, 46.4959409 from the PBF): 1.1 cm at most, 2 cm
  // allowed.
  const auto dir = scratch_dir("footprints-pbf");
  const Environment xml = shipped_town(dir, "town.osm");
  const Environment pbf = shipped_town(dir, "town.osm.pbf");
  CHECK(xml.objects.size() > 300);
  REQUIRE(pbf.objects.size() == xml.objects.size());
  REQUIRE(pbf.vertices.size() == xml.vertices.size());
  REQUIRE(pbf.faces.size() == xml.faces.size());
  double worst_solid = 0.0, worst_decal = 0.0;
  int solids = 0, decals = 0;
  for (std::size_t o = 0; o < xml.objects.size(); ++o) {
    const Object& a = xml.objects[o];
    const Object& b = pbf.objects[o];
    CHECK(b.name == a.name);  // "town:<id>" from both files
    CHECK(b.layer == a.layer);
    CHECK(b.face_count == a.face_count);
    (a.layer == Layer::decal ? decals : solids) += 1;
    double& worst = a.layer == Layer::decal ? worst_decal : worst_solid;
    for (std::uint32_t f = a.first_face; f < a.first_face + a.face_count; ++f)
      for (const std::uint32_t v : xml.faces[f].vertices)
        worst = std::max(worst, glm::length(pbf.vertices[v] - xml.vertices[v]));
  }
  CHECK(solids > 300);
  CHECK(decals >= 19);
  CHECK(worst_solid < 0.02);
  CHECK(worst_decal < 0.02);
}

TEST_CASE("footprints in a CRS PROJ can only ballpark load with a located warning",
          "[footprints]") {
  const auto dir = scratch_dir("footprints-ballpark");
  write(dir / "utm.geojson",
        collection({utm_feature(1, "\"building\":\"yes\"", rect(0.0, 0.0, 12.0, 8.0))}));
  // The same numbers labelled UTM 32N on the International 1924 ellipsoid with no datum.
  run("ogr2ogr -f GPKG " + (dir / "nodatum.gpkg").string() + " " + (dir / "utm.geojson").string() +
      " -a_srs '+proj=utm +zone=32 +ellps=intl +units=m +no_defs' 2>&1");
  write(dir / "a.toml", flat_scene("[[buildings]]\nsource = \"utm.geojson\"\n"));
  write(dir / "b.toml", flat_scene("[[buildings]]\nsource = \"nodatum.gpkg\"\n"));
  auto ballpark_warnings = [](const CompiledScene& c) {
    std::vector<std::string> out;
    for (const std::string& w : c.report.warnings)
      if (w.find("ballpark") != std::string::npos) out.push_back(w);
    return out;
  };
  const CompiledScene accurate = compile_scene_report(dir / "a.toml");
  const CompiledScene ballpark = compile_scene_report(dir / "b.toml");
  CHECK(ballpark_warnings(accurate).empty());
  const std::vector<std::string> w = ballpark_warnings(ballpark);
  REQUIRE(w.size() == 1);
  INFO(w[0]);
  CHECK(w[0].find("b.toml:8:10: ") != std::string::npos);
  CHECK(w[0].find("nodatum.gpkg") != std::string::npos);
  CHECK(ballpark.env.objects.size() == accurate.env.objects.size());
}

TEST_CASE("bad footprint files are located errors", "[footprints]") {
  const auto dir = scratch_dir("footprints-bad");
  auto err = [&](const std::string& file, const std::string& extra = "") {
    write(dir / "scene.toml", flat_scene("[[buildings]]\nsource = \"" + file + "\"\n" + extra));
    return error_of([&] { compile_scene(dir / "scene.toml"); });
  };
  write(dir / "empty.geojson", "{\"type\":\"FeatureCollection\",\"features\":[]}\n");
  CHECK(err("empty.geojson").find("scene.toml:8:10: buildings[1].source: ") != std::string::npos);
  CHECK(err("empty.geojson").find("no features") != std::string::npos);
  write(dir / "cut.geojson",
        collection({utm_feature(1, "\"building\":\"yes\"", rect(0, 0, 9, 9))}).substr(0, 150));
  CHECK(err("cut.geojson").find("cut.geojson: GDAL cannot open it") != std::string::npos);
  CHECK(err("none.geojson").find("cannot open vector file") != std::string::npos);
  {
    // A truncated OSM PBF (the shipped town's first 6 000 of 10 122 bytes): GDAL opens it
    // but cannot parse its data block, so no feature is read (the error adds GDAL's word).
    std::ifstream in(valley / "town.osm.pbf", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 6000);
    std::ofstream(dir / "cut.osm.pbf", std::ios::binary) << bytes.substr(0, 6000);
    const std::string e = err("cut.osm.pbf");
    INFO(e);
    CHECK(e.find("scene.toml:8:10: buildings[1].source: ") != std::string::npos);
    CHECK(e.find("cut.osm.pbf: has no features (empty layers): ") != std::string::npos);
  }
  write(dir / "ok.geojson", collection({utm_feature(1, "\"building\":\"yes\"", rect(0, 0, 9, 9))}));
  CHECK(err("ok.geojson", "layers = \"roads\"\n").find("has no layer \"roads\"") !=
        std::string::npos);
  write(dir / "allbad.geojson",
        collection({utm_feature(1, "\"building\":\"yes\"", {{0, 0}, {9, 9}, {9, 0}, {0, 9}})}));
  CHECK(err("allbad.geojson").find("no usable building or road") != std::string::npos);
}

TEST_CASE("meshes: a convex mesh is one solid, a non-convex one convex patches", "[mesh]") {
  const auto dir = scratch_dir("mesh");
  for (const char* f : {"hangar.gltf", "tower.gltf", "tank.obj", "tank.mtl"})
    std::filesystem::copy(valley / f, dir / f);
  auto object = [](const std::string& name, const std::string& file, const std::string& extra) {
    return "[[object]]\nmodel = \"mesh\"\nname = \"" + name + "\"\nfile = \"" + file +
           "\"\nat = { east = 0.0, north = 0.0 }\n" + extra;
  };
  std::string text = flat_scene(
      object("tower", "tower.gltf",
             "tones.roof = { day_bright = 99, day_dark = 2, night_bright = 3, night_dark = 4 }\n") +
      "[[object]]\nmodel = \"mesh\"\nname = \"tank\"\nfile = \"tank.obj\"\n"
      "at = { east = 100.0, north = 0.0 }\n" +
      "[[object]]\nmodel = \"mesh\"\nname = \"hangar\"\nfile = \"hangar.gltf\"\n"
      "at = { east = 300.0, north = 0.0 }\nheading = 90.0\nscale = 2.0\n");
  write(dir / "scene.toml", text);
  const CompiledScene compiled = compile_scene_report(dir / "scene.toml");
  const Environment& env = compiled.env;
  const auto tower = objects(env, "tower");
  REQUIRE(tower.size() == 1);
  CHECK(tower[0]->face_count == 10);  // eight sides, two octagonal caps
  CHECK(tower[0]->bounds_max.z == Approx(22.0).margin(1e-5));
  int roof = 0;
  for (std::uint32_t f = tower[0]->first_face; f < tower[0]->first_face + tower[0]->face_count; ++f)
    roof += env.faces[f].tones.day_bright == 99.0f;
  CHECK(roof == 1);
  const auto tank = objects(env, "tank");
  REQUIRE(tank.size() == 1);
  CHECK(tank[0]->bounds_min.x == Approx(100.0 - 9.0).margin(1e-4));
  const auto hangar = objects(env, "hangar");
  CHECK(hangar.size() > 1);
  bool noted = false;
  for (const std::string& n : compiled.report.notes)
    noted |= n.find("convex patches") != std::string::npos;
  INFO(compiled.report.notes.size());
  for (const std::string& n : compiled.report.notes) UNSCOPED_INFO(n);
  CHECK(noted);
  // Scale 2 and heading 90: the file's 40 m along x (east at heading 0) runs 80 m south.
  double lo = 1e300, hi = -1e300;
  for (const Object* o : hangar) {
    lo = std::min(lo, o->bounds_min.y);
    hi = std::max(hi, o->bounds_max.y);
  }
  CHECK(hi - lo == Approx(80.0).margin(1e-4));

  // A tone group naming no material, and a truncated file: located errors.
  write(dir / "bad.toml", flat_scene(object("t", "tower.gltf",
                                            "tones.glass = { day_bright = 1, day_dark = 2, "
                                            "night_bright = 3, night_dark = 4 }\n")));
  CHECK(error_of([&] { compile_scene(dir / "bad.toml"); }).find("glass") != std::string::npos);
  std::ifstream in(dir / "tower.gltf");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write(dir / "cut.gltf", bytes.substr(0, bytes.size() / 2));
  write(dir / "cut.toml", flat_scene(object("t", "cut.gltf", "")));
  const std::string e = error_of([&] { compile_scene(dir / "cut.toml"); });
  INFO(e);
  CHECK(e.find("cut.toml:10:8: object[1].file: ") != std::string::npos);
  CHECK(e.find("cannot read the mesh") != std::string::npos);
}
