#pragma once
/// Flight data users already have, read as waypoints: CSV flight logs and KML
/// `gx:Track`s; and the KML a path is written as for viewing in a globe viewer.
///
/// CSV: comma-separated, one header line naming the columns (any order, any case),
/// then one line per sample; blank lines and lines starting with `#` are skipped.
///     time,lat,lon,height[,heading,pitch,roll]
/// `time` in seconds (any zero: the flight clock starts at the first sample), `lat`
/// and `lon` WGS84 degrees, `height` metres. Heights are taken as ellipsoidal (WGS84,
/// what a GNSS receiver logs) unless the flight path's `[track] height` says
/// `above_terrain`. `heading`, `pitch` and `roll` (degrees; all three or none) are the
/// sensor's attitude (see flight/attitude.hpp). Other columns are ignored, so logs with
/// more fields read as they are.
///
/// KML: the first `<gx:Track>`: its `<when>` times (ISO 8601; the flight clock starts at
/// the first), `<gx:coord>lon lat altitude</gx:coord>`, optional
/// `<gx:angles>heading tilt roll</gx:angles>` (tilt read as pitch), and its
/// `altitudeMode`: `absolute` (KML means above mean sea level; with no geoid grid
/// offline it is taken as ellipsoidal — near the shipped scenes the two differ by about
/// 29 m), `relativeToGround` (above terrain), `clampToGround` (the KML default: on the
/// terrain, any altitude ignored).
///
/// Errors name `file:line:column`: a missing column, a line with too few fields, a
/// number that does not parse or is out of range, times that do not increase.
#include <filesystem>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/error.hpp"
#include "core/frame_spec.hpp"

namespace aeoss {

struct TrackPoint {
  double time = 0.0;  ///< seconds from the first sample
  Geodetic position;
  Attitude attitude;  ///< when the track has one
  SourceLocation where;
};

struct Track {
  std::vector<TrackPoint> points;
  bool above_terrain = false;  ///< heights above the terrain rather than ellipsoidal
  bool has_attitude = false;
  bool has_start = false;  ///< `start_utc` known (KML)
  double start_utc = 0.0;  ///< seconds since 1970-01-01T00:00:00Z of the first sample
};

Track read_csv_track(const std::filesystem::path& file);
Track read_kml_track(const std::filesystem::path& file);
/// By extension: `.csv` or `.kml`; a file that cannot be opened, or any other extension,
/// is an InputError at `where` (key `track.file`).
Track read_track(const std::filesystem::path& file, const SourceLocation& where);

/// A KML document with one placemark holding a `gx:Track` (absolute, i.e. ellipsoidal
/// heights) and, for viewers without tracks, the same points as a `LineString`.
/// `start_utc` is the UTC time of `points[0].time == 0`.
std::string track_kml(const std::string& name, const std::vector<TrackPoint>& points,
                      double start_utc);

}  // namespace aeoss
