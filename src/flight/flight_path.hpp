#pragma once
/// The flight-path interpreter: reads `flightpaths/<name>.toml` into a description, and
/// turns the description and the compiled environment into one `FrameSpec` per frame.
///
/// Schema (every key is checked; unknown keys are errors):
///
///     [sequence]
///     name       = "missile-complex-fly-in" # optional; default: the file's stem. The
///                                           # output folder's name: 1 to 100 characters,
///                                           # no '/' or '\\', no control characters,
///                                           # not "." or ".."
///     scene      = "../terrain/missile-complex/scene.toml"   # relative to this file
///     fps        = 30
///     duration   = 8.0                      # sequence seconds; frames = round(duration * fps)
///     seed       = 1                        # optional; noise seed
///     time_lapse = 1.0                      # optional; flight-clock seconds per sequence second
///     start      = "2026-06-21T00:00:00-05:00"  # optional; the flight clock's zero (ISO 8601,
///                                           # quoted), needed by [sun]; the KML track's times
///                                           # (default 2000-01-01T00:00:00Z, or a KML track's
///                                           first)
///     blend      = 2.0                      # optional; flight seconds either side of a
///                                           # waypoint over which the legs blend (default:
///                                           # half the shorter adjacent leg)
///
///     [camera]
///     resolution = [640, 480]
///     fov        = { horizontal = 4.0, vertical = 3.0 }   # degrees; or [[fov]] keys
///     near       = 1.0                      # optional clipping distance, metres
///     # pointing: exactly one of
///     look_at    = { lat = 30.4702, lon = -86.5297, height = 25.0 }  # a geodetic point
///     look_at    = { object = "tank-3" }    # a scene object's centroid
///     along_velocity = { depression = 10.0 }  # along the ground track, degrees below level
///     # ... or [[attitude]] keys, or the heading, pitch and roll columns of a [track]
///
///     [sensor]                              # Frame 4: see flight/sensor_reader.hpp
///     preset = "flir"
///
///     [render]                              # optional: Frames 2 and 3's speed/accuracy choices
///     antialias = true                      # area-coverage edges; false: point samples
///     fog = "exact"                         # or "per_span_linear"
///     curvature = true                      # tones from vertex normals where faces have them
///     min_object_pixels = 1.25              # drop smaller objects; default: a quarter of the
///                                           # transfer function's width
///     resolve_depth = true                  # depth-resolve what the priority list cannot order
///     priority_tree = true                  # false: order solids by centroid distance alone
///
///     [[waypoint]]                          # one (a still camera) or more; or a [track]
///     time = 0.0                            # flight seconds; strictly increasing, or
///     speed = 120.0                         # ground speed (m/s) on the leg that ends here
///     lat = 30.42, lon = -86.53             # WGS84 degrees
///     height = 1500.0                       # ellipsoidal metres, or
///     height_above_terrain = 300.0          # metres above the scene's terrain grid
///
///     [track]                               # instead of [[waypoint]]: flight data
///     file   = "logs/pass.csv"              # .csv or .kml (see flight/track.hpp)
///     height = "ellipsoidal"                # CSV only: or "above_terrain"
///
///     [[attitude]]                          # keyed pointing, interpolated by quaternions
///     time = 0.0
///     heading = 0.0, pitch = -10.0, roll = 0.0   # degrees (see flight/attitude.hpp)
///     interpolation = "linear"              # optional, for the span to the next key
///
///     [[fov]]                               # keyed field of view (zoom)
///     time = 0.0
///     horizontal = 4.0, vertical = 3.0
///     interpolation = "smooth"
///
///     [sun]                                 # optional: light from the sun's position
///     twilight = 6.0                        # degrees; day_night runs 0 → 1 as the sun
///                                           # climbs from −twilight to +twilight
///
///     [[condition]]                         # at least one
///     time = 0.0                            # flight seconds
///     interpolation = "linear"              # optional, for the span to the next key
///     day_night = 1.0                       # 1 full day, 0 full night (not with [sun])
///     fog = { tone = 170, half_distance = 20000.0 }      # half_distance in metres
///     illumination = { azimuth = 315.0, elevation = 45.0, strength = 1.0 }
///                                           # optional; with [sun] only strength
///     sky = 170                             # optional tone where no face is seen; default fog
///     tone
///
///     [[target]]                            # optional: what `aeoss acquire` measures
///     name = "missile"                      # optional label; default: its first object
///     objects = ["missile"]                 # scene objects (their names, without #parts);
///     object = "missile"                    #   or one of them
///     critical_dimension = 3.5              # optional, metres > 0; default: the square root
///                                           # of the objects' projected area, per frame
///     n50 = { detection = 1.0, recognition = 4.0, identification = 6.4 }
///                                           # optional cycles for 50 % probability, > 0
///
/// Clocks. Frame n (1-based) is at sequence time (n − 1) / fps, `FrameSpec::time`, and at
/// flight time `time_lapse` times that, `FrameSpec::flight_time`. Waypoint, attitude,
/// field-of-view and condition keys are on the flight clock, so a 24-hour day plays in
/// ten seconds with `time_lapse = 8640`. Sensor settings are keyed by the sensor reader
/// on the sequence clock. Before the first key or after the last, a keyed value holds.
///
/// Position. Horizontal motion follows geodesics blended through the waypoints (see
/// flight/geodesic_path.hpp: C1, passing each waypoint at its time); heights above
/// terrain are resolved to ellipsoidal heights at the waypoints, then interpolated like
/// ellipsoidal ones (so the path is smooth, not terrain-following between waypoints).
/// The geodetic position maps to the scene's east-north-up frame through
/// GeographicLib's LocalCartesian about the scene origin, in double precision.
///
/// Interpolation. `linear` mixes keys in proportion to time, `smooth` by the cubic
/// smoothstep 3x² − 2x³ (no sudden change of rate at the keys). Attitudes interpolate by
/// spherical linear interpolation of quaternions; the field of view interpolates the
/// logarithm of the half-angle tangents (a steady zoom rate); light directions by
/// normalized linear mixing; everything else linearly in value.
///
/// Checks. Errors (InputError, `file:line:column: key: what`): times out of order or two
/// keys at one time, latitude beyond ±90°, no frames, a look-at point at the camera, an
/// unknown look-at object, pointing along the velocity of a camera that does not move,
/// bad track files (flight/track.hpp). A camera below the terrain is only a warning
/// (`path_warnings`).
///
/// Sun. The solar position (flight/solar_position.hpp) at the scene origin at
/// `start` plus the flight time gives the light direction (below the horizon at night),
/// and day_night = smoothstep((elevation + twilight) / (2 twilight)).
#include <filesystem>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "core/toml_reader.hpp"
#include "flight/geodesic_path.hpp"
#include "flight/sensor_reader.hpp"

namespace aeoss {

enum class Interpolation { linear, smooth };
inline constexpr Named<Interpolation> interpolation_names[] = {{Interpolation::linear, "linear"},
                                                               {Interpolation::smooth, "smooth"}};
constexpr std::span<const Named<Interpolation>> names(Interpolation) { return interpolation_names; }

struct Waypoint {
  double time = 0.0;  ///< flight seconds
  Geodetic position;  ///< height is above the terrain when `above_terrain`
  bool above_terrain = false;
  SourceLocation where;
};

struct AttitudeKey {
  double time = 0.0;
  Attitude attitude;
  Interpolation interpolation = Interpolation::linear;
  SourceLocation where;
};

struct FovKey {
  double time = 0.0;
  double horizontal = 0.0, vertical = 0.0;  ///< degrees
  Interpolation interpolation = Interpolation::linear;
  SourceLocation where;
};

struct ConditionKey {
  double time = 0.0;
  double day_night = 1.0;
  double fog_tone = 0.0;
  double fog_half_distance = 0.0;
  double azimuth = 315.0;   ///< degrees clockwise from north, toward the light
  double elevation = 45.0;  ///< degrees above the horizon
  double strength = 1.0;
  double sky_tone = 0.0;
  Interpolation interpolation = Interpolation::linear;
  SourceLocation where;
};

/// A target for acquisition figures (`[[target]]`, see analysis/acquire.hpp).
struct Target {
  std::string name;
  std::vector<LocatedString> objects;  ///< scene object names, as written
  double critical_dimension = 0.0;     ///< metres; 0: the square root of the projected area
  double n50_detection = 1.0, n50_recognition = 4.0, n50_identification = 6.4;  ///< cycles
  SourceLocation where;
};

enum class Pointing { look_at_point, look_at_object, along_velocity, keyed };

struct FlightPath {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path scene;  ///< resolved against the flight file's folder
  SourceLocation scene_where;   ///< where the flight file names it (`sequence.scene`)
  double fps = 30.0;
  int frame_count = 0;
  std::uint64_t seed = 1;
  double time_lapse = 1.0;  ///< flight seconds per sequence second
  bool has_start = false;
  double start_utc =
      946684800.0;  ///< the flight clock's zero, seconds since 1970 (default 2000-01-01)
  int width = 0, height = 0;
  double near = 1.0;

  Pointing pointing = Pointing::look_at_point;
  Geodetic look_at;
  std::string look_at_object;
  SourceLocation look_at_where;
  double depression = 0.0;  ///< degrees below level, along_velocity
  std::vector<AttitudeKey> attitude;
  std::vector<FovKey> fov;  ///< one key for a fixed field of view

  SensorSchedule sensor;
  SourceLocation
      sensor_where;  ///< `[sensor]`'s kernel (or the table): where a Frame 4 check points
  RenderSettings render;
  std::vector<Waypoint> waypoints;
  GeodesicPath route;  ///< the horizontal motion through `waypoints`

  bool sun = false;       ///< light and day/night from the solar position
  double twilight = 6.0;  ///< degrees
  SourceLocation sun_where;
  std::vector<ConditionKey> conditions;
  std::vector<Target> targets;
};

/// Why `name` cannot be a sequence name (see the schema), or empty when it can.
std::string sequence_name_problem(const std::string& name);

/// Reads and checks a flight-path file (and its track file). Throws `InputError`.
FlightPath read_flight_path(const std::filesystem::path& file);

/// Reads a `[render]` table (see the schema above).
RenderSettings read_render_settings(const TomlTable& table);

/// The frame's specification (frame is 1-based). Depends on nothing but the path, the
/// environment and the frame number, so any frame range gives the same frames. Throws
/// `InputError` for a pose that cannot be formed (look-at point at the camera, a named
/// object the scene lacks, along the velocity of a camera that does not move).
FrameSpec frame_spec(const FlightPath& path, const Environment& env, int frame);

/// Every frame of the sequence, or the listed ones (1-based), in order; cheaper per
/// frame than repeated `frame_spec` calls (heights and targets resolve once).
std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env);
std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env,
                                   const std::vector<int>& frames);

/// Checks each target's objects against the scene: an object the scene does not have
/// is an `InputError` at the name's place in the flight-path file.
void check_targets(const FlightPath& path, const Environment& env);

/// Warnings about a path that can be flown but is probably not what was meant: frames
/// where the camera is below the terrain, each as `file:line:column: key: what`
/// naming the waypoint whose leg it is.
std::vector<std::string> path_warnings(const FlightPath& path, const Environment& env);

}  // namespace aeoss
