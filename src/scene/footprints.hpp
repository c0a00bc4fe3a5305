#pragma once
/// Buildings and roads from vector data: any file GDAL/OGR reads (GeoJSON, OpenStreetMap
/// XML or PBF, shapefile, GeoPackage, ...), in any CRS PROJ knows.
///
/// Scene keys (one `[[buildings]]` table per file):
///
///     [[buildings]]
///     source         = "town.osm"   # path relative to the scene file
///     layers         = ["multipolygons", "lines"]  # default: every layer of the file
///     storey         = 3.0          # metres per `building:levels` (default 3)
///     default_height = 6.0          # metres, when neither height nor levels is given (6)
///     roof_pitch     = 30.0         # degrees of gabled and hipped roofs without
///                                   # `roof:height` (default 30)
///     sink           = 0.2          # metres the walls reach below the lowest ground point
///                                   # under the footprint (default 0.2, 0..10)
///     tone_key       = "building"   # attribute that picks the tones (default "building")
///     tones.default  = { roof = { ... }, walls = { ... } }   # (210/140/60/50, 150/100/150/140)
///     tones.<value>  = { roof = { ... }, walls = { ... } }   # for tone_key = value
///     roads          = true         # lines with `highway` become roads (default true)
///     road_widths    = { default = 6.0, primary = 10.0 }     # metres by `highway` value
///     road_tones     = { ... }      # (default 90/75/110/105)
///     road_lift      = 0.1          # metres above the terrain (default 0.1, 0.02..1)
///
/// Attributes are read from a field of that name, or from OSM's `other_tags` (the OGR OSM
/// driver keeps keys it has no field for there). A polygon is a building when it has a
/// `building` attribute other than "no", or when its layer has no `building` field at all
/// (a plain footprint file). A line is a road when it has a `highway` attribute.
///
/// A building: its height from `height` (metres, to the top), else `building:levels` x
/// `storey` (the walls; a pitched roof adds its rise above), else `default_height`. Its
/// roof from `roof:shape`: `flat` (default), `gabled`, `hipped` and `pyramidal` on a
/// rectangular footprint (four corners within 3 degrees of square; the ridge along the
/// longer side; rise from `roof:height`, else half the width x tan(roof_pitch), at most
/// half the height); `hipped` and `pyramidal` also on any other convex footprint without
/// holes, and `gabled` on any other convex one of four corners (shapes.hpp's
/// `add_convex_roof_building`: every roof face at one slope, a gabled roof's faces over the
/// longer pair of opposite sides; rise from `roof:height`, else `convex_roof_reach` x
/// tan(roof_pitch), at most half the height); `hipped` also on any other footprint of at
/// most 200 corners, holes included, from its straight skeleton (skeleton.hpp,
/// `add_skeleton_roof_building`: rise from `roof:height`, else the skeleton's reach x
/// tan(roof_pitch), at most half the height), and `gabled` the same with a gable at each
/// wing's end (`make_gables`; none found: flat); pitched roofs on other footprints are
/// flat, and counted in a note.
/// Its base is the lowest ground under the footprint (its corners, points every half grid
/// spacing along its edges and the grid nodes inside), less `sink`; the roof's height is
/// measured from that lowest point, so walls reach into rising ground and no slope shows
/// beneath them. A non-convex footprint, or one with holes (courtyards; each hole joined to
/// the outline by a cut), is split into convex prisms, one part each, as the `prism` page
/// does. A multipolygon makes one building per polygon.
///
/// A road follows the terrain as the `road` page does (a decal); a line is cut where it
/// bends by more than 120 degrees.
///
/// Bad geometry (empty, fewer than three corners, a repeated corner, no area, a
/// self-intersecting ring, a hole outside its outline) is one warning per feature, naming
/// the file and the feature's id (`osm_id`/`osm_way_id`, else an `id` field, else OGR's
/// feature id), and that feature is skipped. A file GDAL cannot open, a layer that does
/// not exist, no CRS, or a file with no building or road at all is an `InputError` at the
/// `source` key. A layer whose CRS PROJ can take to WGS84 only by its ballpark
/// transformation (no known datum shift: positions may be hundreds of metres off) is read,
/// with one warning naming the file and the layer.
///
/// Objects are named `<stem>:<feature id>`, the stem of `town.osm.pbf` being `town`, as
/// that of its XML twin `town.osm` is.
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/toml_reader.hpp"

namespace aeoss {

struct FootprintReport {
  int buildings = 0;  ///< buildings added
  int parts = 0;      ///< convex parts of them
  int roads = 0;      ///< road objects added
  int skipped = 0;    ///< features skipped with a warning
  std::vector<std::string> notes;
  std::vector<std::string> warnings;
};

/// Reads one `[[buildings]]` table and adds its buildings (solids) and roads (decals) to
/// `env`, standing on `env.terrain`. Throws `InputError`.
FootprintReport add_footprints(Environment& env, const TomlTable& table);

}  // namespace aeoss
