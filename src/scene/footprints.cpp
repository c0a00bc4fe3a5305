#include "scene/footprints.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogrsf_frmts.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "scene/gdal_support.hpp"
#include "scene/model_book.hpp"
#include "scene/shapes.hpp"

namespace aeoss {

namespace {

using gdal_support::QuietGdal;
using gdal_support::register_gdal;

/// The value of `key` in an OSM `other_tags` hstore text (`"k"=>"v","k2"=>"v2"`).
std::optional<std::string> hstore_value(const std::string& text, const std::string& key) {
  std::size_t i = 0;
  auto quoted = [&](std::string& out) {
    while (i < text.size() && text[i] != '"') ++i;
    if (i >= text.size()) return false;
    ++i;
    out.clear();
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      out += text[i++];
    }
    if (i >= text.size()) return false;
    ++i;
    return true;
  };
  std::string k, v;
  while (quoted(k) && quoted(v))
    if (k == key) return v;
  return std::nullopt;
}

/// A feature's attribute: its field, else OSM's other_tags; empty values are absent.
std::optional<std::string> attribute(OGRFeature& feature, const std::string& key) {
  const int field = feature.GetFieldIndex(key.c_str());
  if (field >= 0) {
    if (!feature.IsFieldSetAndNotNull(field)) return std::nullopt;
    std::string v = feature.GetFieldAsString(field);
    if (v.empty()) return std::nullopt;
    return v;
  }
  const int tags = feature.GetFieldIndex("other_tags");
  if (tags >= 0 && feature.IsFieldSetAndNotNull(tags))
    return hstore_value(feature.GetFieldAsString(tags), key);
  return std::nullopt;
}

/// The leading number of a text ("12", "12.5 m"), or nothing.
std::optional<double> leading_number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string feature_id(OGRFeature& feature) {
  for (const char* key : {"osm_id", "osm_way_id", "id", "ID", "osm_id"}) {
    const int field = feature.GetFieldIndex(key);
    if (field >= 0 && feature.IsFieldSetAndNotNull(field)) {
      const std::string v = feature.GetFieldAsString(field);
      if (!v.empty()) return std::string(std::string_view(key) == "osm_way_id" ? "way " : "") + v;
    }
  }
  return std::to_string(feature.GetFID());
}

double cross2(const dvec2& o, const dvec2& a, const dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

bool proper_cross(const dvec2& a, const dvec2& b, const dvec2& c, const dvec2& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a),
               d4 = cross2(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool inside(const std::vector<dvec2>& ring, const dvec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    if ((ring[i].y > p.y) != (ring[j].y > p.y) &&
        p.x < (ring[j].x - ring[i].x) * (p.y - ring[i].y) / (ring[j].y - ring[i].y) + ring[i].x)
      in = !in;
  return in;
}

/// Joins each hole (clockwise) to the outline (counter-clockwise) by a cut from the hole's
/// easternmost corner to the nearest outline corner it sees, giving one weakly simple
/// polygon that `convex_pieces` splits. Empty when no cut is found.
std::vector<dvec2> join_holes(std::vector<dvec2> outline, std::vector<std::vector<dvec2>> holes) {
  std::sort(holes.begin(), holes.end(), [](const auto& a, const auto& b) {
    auto east = [](const auto& r) {
      return std::max_element(r.begin(), r.end(), [](auto p, auto q) { return p.x < q.x; })->x;
    };
    return east(a) > east(b);
  });
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const std::vector<dvec2>& hole = holes[h];
    const std::size_t m = static_cast<std::size_t>(
        std::max_element(hole.begin(), hole.end(), [](auto p, auto q) { return p.x < q.x; }) -
        hole.begin());
    const dvec2 M = hole[m];
    std::vector<std::size_t> order(outline.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return glm::length(outline[a] - M) < glm::length(outline[b] - M);
    });
    std::optional<std::size_t> chosen;
    for (std::size_t p : order) {
      const dvec2 P = outline[p];
      bool clear = true;
      auto check = [&](const std::vector<dvec2>& ring) {
        for (std::size_t i = 0; i < ring.size() && clear; ++i)
          if (proper_cross(M, P, ring[i], ring[(i + 1) % ring.size()])) clear = false;
      };
      check(outline);
      for (std::size_t k = h; k < holes.size(); ++k) check(holes[k]);
      const dvec2 mid = 0.5 * (M + P);
      if (clear && inside(outline, mid) && !inside(hole, mid)) {
        chosen = p;
        break;
      }
    }
    if (!chosen) return {};
    std::vector<dvec2> joined(outline.begin(),
                              outline.begin() + static_cast<std::ptrdiff_t>(*chosen + 1));
    for (std::size_t k = 0; k <= hole.size(); ++k) joined.push_back(hole[(m + k) % hole.size()]);
    joined.insert(joined.end(), outline.begin() + static_cast<std::ptrdiff_t>(*chosen),
                  outline.end());
    outline = std::move(joined);
  }
  return outline;
}

struct ToneSet {
  FourTones roof{210, 140, 60, 50};
  FourTones walls{150, 100, 150, 140};
};

ToneSet read_tone_set(const TomlTable& t, const ToneSet& fallback) {
  ToneSet s = fallback;
  if (t.has("roof")) s.roof = read_tones(t.table("roof"));
  if (t.has("walls")) s.walls = read_tones(t.table("walls"));
  return s;
}

}  // namespace

FootprintReport add_footprints(Environment& env, const TomlTable& table) {
  register_gdal();
  FootprintReport report;
  const std::filesystem::path given(table.string("source"));
  const std::filesystem::path file =
      given.is_absolute() ? given : table.file().parent_path() / given;
  const SourceLocation where = table.location("source");
  const std::string name = file.string();
  auto fail = [&](const std::string& what) -> void {
    throw InputError(where, table.path("source"), name + ": " + what);
  };
  std::string layers_text = table.string_or("layers", "");
  const double storey = table.number_or("storey", 3.0, positive);
  const double default_height = table.number_or("default_height", 6.0, positive);
  const double pitch = table.number_or("roof_pitch", 30.0, {1.0, 75.0});
  const double sink = table.number_or("sink", 0.2, {0.0, 10.0});
  const std::string tone_key = table.string_or("tone_key", "building");
  ToneSet default_tones;
  if (const std::optional<TomlTable> t = table.optional_table("tones")) {
    default_tones = read_tone_set(*t, default_tones);
    t->finish();
  }
  std::map<std::string, ToneSet> tone_table;
  for (const TomlTable& t : table.tables("tone_table")) {
    const std::string value = t.string("value");
    tone_table[value] = read_tone_set(t, default_tones);
    t.finish();
  }
  const bool want_roads = table.boolean_or("roads", true);
  const double road_width = table.number_or("road_width", 6.0, positive);
  std::map<std::string, double> road_widths;
  for (const TomlTable& t : table.tables("road_widths")) {
    road_widths[t.string("highway")] = t.number("width", positive);
    t.finish();
  }
  const FourTones road_tones =
      table.has("road_tones") ? read_tones(table.table("road_tones")) : FourTones{90, 75, 110, 105};
  const double road_lift = table.number_or("road_lift", 0.1, {0.02, 1.0});
  table.finish();

  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) fail("cannot open vector file");
  QuietGdal quiet;
  const GDALDatasetUniquePtr ds(GDALDataset::Open(name.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds) fail("GDAL cannot open it as vector data" + QuietGdal::last());
  std::vector<OGRLayer*> layers;
  if (layers_text.empty()) {
    for (int i = 0; i < ds->GetLayerCount(); ++i) layers.push_back(ds->GetLayer(i));
  } else {
    std::size_t start = 0;
    while (start <= layers_text.size()) {
      const std::size_t comma = std::min(layers_text.find(',', start), layers_text.size());
      const std::string layer_name = layers_text.substr(start, comma - start);
      OGRLayer* layer = ds->GetLayerByName(layer_name.c_str());
      if (!layer)
        throw InputError(table.location("layers"), table.path("layers"),
                         name + ": has no layer \"" + layer_name + "\"");
      layers.push_back(layer);
      start = comma + 1;
    }
  }

  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const GeographicLib::LocalCartesian enu(env.origin.lat, env.origin.lon, env.origin.height);
  // Names start with the file's stem; an OSM PBF file's is that of its XML twin
  // ("town.osm.pbf": "town").
  std::string stem = file.stem().string();
  if (file.extension() == ".pbf" && std::filesystem::path(stem).extension() == ".osm")
    stem = std::filesystem::path(stem).stem().string();
  const HeightField& ground = env.terrain;
  std::set<std::string> used_names;
  for (const Object& o : env.objects) used_names.insert(o.name);
  int flat_instead = 0, features_seen = 0;

  for (OGRLayer* layer : layers) {
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    if (!srs)
      fail("layer \"" + std::string(layer->GetName()) + "\" has no coordinate reference system");
    OGRSpatialReference source(*srs);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    bool ballpark = false;
    const gdal_support::Transform to_wgs84 =
        gdal_support::transform_between(source, wgs84, ballpark);
    if (!to_wgs84) fail("PROJ cannot take its CRS to WGS84" + QuietGdal::last());
    if (ballpark)
      report.warnings.push_back(where.str() + ": " + name + ": layer \"" + layer->GetName() +
                                "\": " + gdal_support::ballpark_warning(source));
    const bool layer_has_building = layer->GetLayerDefn()->GetFieldIndex("building") >= 0 ||
                                    layer->GetLayerDefn()->GetFieldIndex("other_tags") >= 0;
    layer->ResetReading();
    for (OGRFeatureUniquePtr feature(layer->GetNextFeature()); feature;
         feature.reset(layer->GetNextFeature())) {
      ++features_seen;
      const std::string id = feature_id(*feature);
      auto warn = [&](const std::string& what) {
        report.warnings.push_back(where.str() + ": " + name + ": feature " + id + ": " + what +
                                  "; skipped");
        ++report.skipped;
      };
      const OGRGeometry* geometry = feature->GetGeometryRef();
      const std::optional<std::string> building = attribute(*feature, "building");
      const std::optional<std::string> highway = attribute(*feature, "highway");
      const OGRwkbGeometryType type =
          geometry ? wkbFlatten(geometry->getGeometryType()) : wkbUnknown;
      const bool areal = type == wkbPolygon || type == wkbMultiPolygon;
      const bool linear = type == wkbLineString || type == wkbMultiLineString;
      const bool is_building = (building ? *building != "no" : !layer_has_building);
      if (!geometry || geometry->IsEmpty()) {
        if (building || highway || !layer_has_building) warn("empty geometry");
        continue;
      }
      if (!(areal && is_building) && !(linear && highway && want_roads)) continue;

      std::unique_ptr<OGRGeometry> g(geometry->clone());
      if (g->transform(to_wgs84.get()) != OGRERR_NONE) {
        warn("PROJ cannot take it to WGS84");
        continue;
      }
      // A longitude or latitude out of range (or not a number) has no place on the
      // ellipsoid: GeographicLib would give NaN for it.
      OGREnvelope box;
      g->getEnvelope(&box);
      if (!(box.MinX >= -180.0 && box.MaxX <= 180.0 && box.MinY >= -90.0 && box.MaxY <= 90.0)) {
        warn("a point outside longitude -180 to 180 or latitude -90 to 90 degrees");
        continue;
      }
      // ENU (east, north) of a WGS84 point on the terrain: placed at the origin's height,
      // then again at the ground's geodetic height there (the horizontal lean of height).
      auto to_enu = [&](double lon, double lat) {
        double e, n, u, glat, glon, h;
        enu.Forward(lat, lon, env.origin.height, e, n, u);
        enu.Reverse(e, n, ground.height_at(e, n), glat, glon, h);
        enu.Forward(lat, lon, h, e, n, u);
        return dvec2(e, n);
      };
      auto ring_points = [&](const OGRLinearRing* ring, bool closed) {
        std::vector<dvec2> pts;
        for (int i = 0; i < ring->getNumPoints(); ++i)
          pts.push_back(to_enu(ring->getX(i), ring->getY(i)));
        if (closed && pts.size() > 1 && glm::length(pts.front() - pts.back()) < 1e-3)
          pts.pop_back();
        return pts;
      };

      if (linear) {
        std::vector<const OGRLineString*> lines;
        if (type == wkbLineString) {
          lines.push_back(g->toLineString());
        } else {
          for (const OGRLineString* l : *g->toMultiLineString()) lines.push_back(l);
        }
        double width = road_width;
        if (const auto it = road_widths.find(*highway); it != road_widths.end()) width = it->second;
        std::string object_name = stem + ":" + id;
        for (int k = 2; used_names.count(object_name); ++k)
          object_name = stem + ":" + id + "." + std::to_string(k);
        std::vector<std::vector<dvec2>> strips;
        bool bad = false;
        for (const OGRLineString* l : lines) {
          std::vector<dvec2> pts;
          for (int i = 0; i < l->getNumPoints(); ++i) pts.push_back(to_enu(l->getX(i), l->getY(i)));
          for (std::size_t i = 0; i + 1 < pts.size(); ++i)
            if (glm::length(pts[i + 1] - pts[i]) < 1e-3) bad = true;
          if (bad || pts.size() < 2) {
            warn(pts.size() < 2 ? "a line of fewer than two points" : "a repeated point");
            bad = true;
            break;
          }
          // Cut where the line bends by more than 120 degrees.
          std::vector<dvec2> strip{pts[0]};
          for (std::size_t i = 1; i < pts.size(); ++i) {
            strip.push_back(pts[i]);
            if (i + 1 < pts.size()) {
              const dvec2 a = glm::normalize(pts[i] - pts[i - 1]),
                          b = glm::normalize(pts[i + 1] - pts[i]);
              if (glm::dot(a, b) < std::cos(120.0 * degrees) + 1e-9) {
                strips.push_back(strip);
                strip = {pts[i]};
              }
            }
          }
          strips.push_back(strip);
        }
        if (bad) continue;
        SolidBuilder out(env, object_name, Layer::decal, where, table.path("source"));
        Placement place;
        place.heading = 90.0;  // local x east, y north
        place.terrain = &env.terrain;
        for (const std::vector<dvec2>& strip : strips)
          if (const std::string why =
                  add_road_strip(out, place, strip, width, road_lift, 10.0, road_tones);
              !why.empty())
            out.fail("feature " + id + ": " + why);
        out.finish();
        used_names.insert(object_name);
        ++report.roads;
        continue;
      }

      // A building per polygon.
      std::vector<const OGRPolygon*> polygons;
      if (type == wkbPolygon) {
        polygons.push_back(g->toPolygon());
      } else {
        for (const OGRPolygon* p : *g->toMultiPolygon()) polygons.push_back(p);
      }
      const std::string tone_value = attribute(*feature, tone_key).value_or("");
      const auto tone_it = tone_table.find(tone_value);
      const ToneSet& tones = tone_it != tone_table.end() ? tone_it->second : default_tones;
      const std::optional<std::string> height_text = attribute(*feature, "height");
      const std::optional<std::string> levels_text = attribute(*feature, "building:levels");
      const std::optional<std::string> roof_height_text = attribute(*feature, "roof:height");
      std::string roof_shape = attribute(*feature, "roof:shape").value_or("flat");
      std::optional<double> height_value, levels_value, roof_height_value;
      if (height_text) height_value = leading_number(*height_text);
      if (levels_text) levels_value = leading_number(*levels_text);
      if (roof_height_text) roof_height_value = leading_number(*roof_height_text);
      if ((height_value && !(*height_value > 0 && *height_value < 1000)) ||
          (height_text && !height_value)) {
        warn("height \"" + *height_text + "\" is not a height in metres");
        continue;
      }
      if ((levels_value && !(*levels_value > 0 && *levels_value < 300)) ||
          (levels_text && !levels_value)) {
        warn("building:levels \"" + *levels_text + "\" is not a number of storeys");
        continue;
      }

      std::vector<std::vector<std::vector<dvec2>>> shapes;  // per polygon: outline, holes
      std::string problem;
      for (const OGRPolygon* polygon : polygons) {
        std::vector<std::vector<dvec2>> rings;
        const OGRLinearRing* outer = polygon->getExteriorRing();
        if (!outer || outer->IsEmpty()) {
          problem = "empty geometry";
          break;
        }
        rings.push_back(ring_points(outer, true));
        for (int h = 0; h < polygon->getNumInteriorRings(); ++h)
          rings.push_back(ring_points(polygon->getInteriorRing(h), true));
        for (std::size_t r = 0; r < rings.size() && problem.empty(); ++r) {
          std::vector<dvec2>& ring = rings[r];
          if (ring.size() < 3) {
            problem = "a ring of fewer than three corners";
            break;
          }
          for (std::size_t i = 0; i < ring.size(); ++i)
            if (glm::length(ring[i] - ring[(i + 1) % ring.size()]) < 1e-3) {
              problem = "a repeated corner (corner " + std::to_string(i + 1) + ")";
              break;
            }
          if (!problem.empty()) break;
          const double area = twice_signed_area(ring);
          if (std::abs(area) < 1e-6) {
            problem = "a ring with no area";
            break;
          }
          for (std::size_t i = 0; i < ring.size() && problem.empty(); ++i)
            for (std::size_t j = i + 2; j < ring.size(); ++j) {
              if (i == 0 && j == ring.size() - 1) continue;
              if (proper_cross(ring[i], ring[i + 1], ring[j], ring[(j + 1) % ring.size()])) {
                problem = "a self-intersecting ring";
                break;
              }
            }
          // Outline counter-clockwise, holes clockwise (seen from above).
          if ((r == 0) != (area > 0)) std::reverse(ring.begin(), ring.end());
          if (r > 0 && problem.empty())
            for (const dvec2& p : ring)
              if (!inside(rings[0], p)) {
                problem = "a hole outside its outline";
                break;
              }
        }
        if (!problem.empty()) break;
        shapes.push_back(rings);
      }
      if (!problem.empty()) {
        warn(problem);
        continue;
      }

      for (std::size_t s = 0; s < shapes.size(); ++s) {
        const std::vector<dvec2>& outline = shapes[s][0];
        const std::vector<std::vector<dvec2>> holes(shapes[s].begin() + 1, shapes[s].end());
        const std::vector<dvec2> joined = holes.empty() ? outline : join_holes(outline, holes);
        std::vector<std::vector<dvec2>> pieces =
            joined.empty() ? std::vector<std::vector<dvec2>>{} : convex_pieces(joined);
        if (pieces.empty()) {
          warn(holes.empty() ? "a self-intersecting ring" : "holes that cannot be cut free");
          break;
        }
        // The lowest ground under the footprint.
        double low = 1e300;
        for (const std::vector<dvec2>& ring : shapes[s])
          for (std::size_t i = 0; i < ring.size(); ++i) {
            const dvec2 a = ring[i], b = ring[(i + 1) % ring.size()];
            const double step = ground.empty() ? 1e9 : ground.spacing / 2;
            const int n = std::max(1, static_cast<int>(std::ceil(glm::length(b - a) / step)));
            for (int k = 0; k < n; ++k) {
              const dvec2 q = a + (b - a) * (static_cast<double>(k) / n);
              low = std::min(low, ground.height_at(q.x, q.y));
            }
          }
        if (!ground.empty()) {
          dvec2 lo(1e300), hi(-1e300);
          for (const dvec2& p : outline) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
          }
          const int i0 =
              std::max(0, static_cast<int>(std::ceil((lo.x - ground.west) / ground.spacing)));
          const int i1 =
              std::min(ground.columns - 1,
                       static_cast<int>(std::floor((hi.x - ground.west) / ground.spacing)));
          const int j0 =
              std::max(0, static_cast<int>(std::ceil((lo.y - ground.south) / ground.spacing)));
          const int j1 =
              std::min(ground.rows - 1,
                       static_cast<int>(std::floor((hi.y - ground.south) / ground.spacing)));
          for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
              const dvec2 p(ground.west + i * ground.spacing, ground.south + j * ground.spacing);
              if (inside(outline, p))
                low =
                    std::min(low, ground.heights[static_cast<std::size_t>(j) * ground.columns + i]);
            }
        }
        const double base = low - sink;

        // A rectangle (four corners within 3 degrees of square) may carry a pitched roof.
        bool rectangle = holes.empty() && outline.size() == 4;
        for (std::size_t i = 0; i < 4 && rectangle; ++i) {
          const dvec2 a = glm::normalize(outline[(i + 1) % 4] - outline[i]);
          const dvec2 b = glm::normalize(outline[(i + 2) % 4] - outline[(i + 1) % 4]);
          if (std::abs(glm::dot(a, b)) > std::sin(3.0 * degrees)) rectangle = false;
        }
        const bool pitched =
            roof_shape == "gabled" || roof_shape == "hipped" || roof_shape == "pyramidal";
        const bool pitch_it = pitched && rectangle;
        // Any other convex outline may carry a hipped or pyramidal roof, and one of four
        // corners a gabled roof.
        const ConvexRoof convex_kind = roof_shape == "gabled"      ? ConvexRoof::gabled
                                       : roof_shape == "pyramidal" ? ConvexRoof::pyramidal
                                                                   : ConvexRoof::hipped;
        const bool roof_convex = pitched && !pitch_it && holes.empty() && pieces.size() == 1 &&
                                 convex_roof_fits(pieces[0], convex_kind);
        // A hipped roof over any other outline, holes and all, from its straight
        // skeleton (up to 200 corners: 10 ms at 200, see skeleton.hpp); gabled, the
        // same with a gable at the end of each wing (none: flat, in the note).
        std::optional<StraightSkeleton> skeleton;
        std::size_t corners = 0;
        for (const std::vector<dvec2>& ring : shapes[s]) corners += ring.size();
        if ((roof_shape == "hipped" || roof_shape == "gabled") && !pitch_it && !roof_convex &&
            corners <= 200)
          skeleton = straight_skeleton(outline, holes);
        if (skeleton && roof_shape == "gabled" && make_gables(*skeleton) == 0) skeleton.reset();
        if (pitched && !pitch_it && !roof_convex && !skeleton) ++flat_instead;
        double length = 0, width = 0;
        dvec2 along(1, 0), centre(0);
        if (pitch_it) {
          const double s0 =
              0.5 * (glm::length(outline[1] - outline[0]) + glm::length(outline[3] - outline[2]));
          const double s1 =
              0.5 * (glm::length(outline[2] - outline[1]) + glm::length(outline[0] - outline[3]));
          along = s0 >= s1 ? outline[1] - outline[0] : outline[2] - outline[1];
          length = std::max(s0, s1);
          width = std::min(s0, s1);
          for (const dvec2& p : outline) centre += p / 4.0;
        }
        double rise = 0.0;
        if (pitch_it || roof_convex || skeleton)
          rise = roof_height_value ? *roof_height_value
                                   : (pitch_it      ? width / 2
                                      : roof_convex ? convex_roof_reach(pieces[0], convex_kind)
                                                    : skeleton->reach) *
                                         std::tan(pitch * degrees);
        double top = 0, eave = 0;  // metres above the lowest ground point
        if (height_value) {
          top = *height_value;
          rise = std::min(rise, top / 2);
          eave = top - rise;
        } else if (levels_value) {
          eave = *levels_value * storey;
          top = eave + rise;
        } else {
          top = default_height;
          rise = std::min(rise, top / 2);
          eave = top - rise;
        }
        std::string object_name =
            stem + ":" + id + (shapes.size() > 1 ? "." + std::to_string(s + 1) : "");
        for (int k = 2; used_names.count(object_name); ++k)
          object_name = stem + ":" + id + "." + std::to_string(s + 1) + "." + std::to_string(k);
        SolidBuilder out(env, object_name, Layer::solid, where, table.path("source"));
        Placement place;
        place.terrain = &env.terrain;
        if (pitch_it && rise > 1e-3) {
          place.at = dvec3(centre, base);
          place.heading = std::atan2(along.x, along.y) / degrees;
          if (roof_shape == "gabled")
            add_gable_building(out, place, length, width, eave + sink, top + sink, tones.roof,
                               tones.walls);
          else
            add_hip_building(out, place, length, width, eave + sink, top + sink,
                             roof_shape == "hipped" ? std::max(length - width, 0.0) : 0.0,
                             tones.roof, tones.walls);
          report.parts += 1;
        } else if (roof_convex && rise > 1e-3) {
          place.at = dvec3(0.0, 0.0, base);
          place.heading = 90.0;
          add_convex_roof_building(out, place, pieces[0], convex_kind, eave + sink, rise,
                                   tones.roof, tones.walls);
          report.parts += 1;
        } else if (skeleton && rise > 1e-3) {
          place.at = dvec3(0.0, 0.0, base);
          place.heading = 90.0;
          report.parts += add_skeleton_roof_building(out, place, *skeleton, eave + sink, rise,
                                                     tones.roof, tones.walls);
        } else {
          // Placement with heading 90: local x east, y north, z up from `base`.
          place.at = dvec3(0.0, 0.0, base);
          place.heading = 90.0;
          add_split_prism(out, place, shapes[s], pieces, 0.0, top + sink, tones.roof, tones.walls);
          report.parts += static_cast<int>(pieces.size());
        }
        out.finish();
        used_names.insert(object_name);
        ++report.buildings;
      }
    }
  }
  if (flat_instead > 0)
    report.notes.push_back(where.str() + ": " + name + ": " + std::to_string(flat_instead) +
                           (flat_instead == 1 ? " building got a flat roof for its"
                                              : " buildings got flat roofs for their") +
                           " pitched roof:shape: pyramidal on a "
                           "footprint that is not convex, gabled on one without the end of a "
                           "wing (a side between two of opposite direction), or either on "
                           "one of more than 200 corners");
  if (report.buildings + report.roads == 0)
    fail(features_seen == 0 ? "has no features (empty layers)" + QuietGdal::last()
                            : "has no usable building or road (" + std::to_string(features_seen) +
                                  " features, " + std::to_string(report.skipped) + " skipped)");
  return report;
}

}  // namespace aeoss
