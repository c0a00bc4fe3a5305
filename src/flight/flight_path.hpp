#pragma once
/// The flight-path interpreter: reads `flightpaths/<name>.toml` into a description, and
/// turns the description and the compiled environment into one `FrameSpec` per frame.
///
/// Schema (every key is checked; unknown keys are errors):
///
///     [sequence]
///     name     = "missile-complex-fly-in"   # optional; default: the file's stem
///     scene    = "../terrain/missile-complex/scene.toml"   # relative to this file
///     fps      = 30
///     duration = 8.0                        # seconds; frames = round(duration * fps)
///     seed     = 1                          # optional; noise seed
///
///     [camera]
///     resolution = [640, 480]
///     fov        = { horizontal = 4.0, vertical = 3.0 }   # degrees
///     look_at    = { lat = 30.4702, lon = -86.5297, height = 25.0 }
///     near       = 1.0                      # optional clipping distance, metres
///
///     [sensor]                              # Frame 4: see flight/sensor_reader.hpp
///     preset = "flir"
///
///     [[waypoint]]                          # at least two, times strictly increasing
///     time = 0.0                            # seconds
///     lat = 30.42, lon = -86.53, height = 1500.0         # WGS84, ellipsoidal metres
///
///     [[condition]]                         # at least one; interpolated linearly in time
///     time = 0.0
///     day_night = 1.0                       # 1 full day, 0 full night
///     fog = { tone = 170, half_distance = 20000.0 }      # half_distance in metres
///     illumination = { azimuth = 315.0, elevation = 45.0, strength = 1.0 }  # optional
///     sky = 170                             # optional tone where no face is seen; default fog tone
///
/// Frame n (1-based) is at time (n − 1) / fps. Before the first key or after the last,
/// a keyed value holds. Positions interpolate linearly in latitude, longitude and
/// height between waypoints, then map to the scene's east-north-up frame through
/// GeographicLib's LocalCartesian about the scene origin.
#include <filesystem>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/frame_spec.hpp"
#include "flight/sensor_reader.hpp"

namespace aeoss {

struct Waypoint {
  double time = 0.0;
  Geodetic position;
  SourceLocation where;
};

struct ConditionKey {
  double time = 0.0;
  double day_night = 1.0;
  double fog_tone = 0.0;
  double fog_half_distance = 0.0;
  double azimuth = 315.0;    ///< degrees clockwise from north, toward the light
  double elevation = 45.0;   ///< degrees above the horizon
  double strength = 1.0;
  double sky_tone = 0.0;
  SourceLocation where;
};

struct FlightPath {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path scene;  ///< resolved against the flight file's folder
  double fps = 30.0;
  int frame_count = 0;
  std::uint64_t seed = 1;
  int width = 0, height = 0;
  double fov_horizontal = 0.0, fov_vertical = 0.0;  ///< degrees
  double near = 1.0;
  Geodetic look_at;
  SourceLocation look_at_where;
  SensorSchedule sensor;
  std::vector<Waypoint> waypoints;
  std::vector<ConditionKey> conditions;
};

/// Reads and checks a flight-path file. Throws `InputError`.
FlightPath read_flight_path(const std::filesystem::path& file);

/// The frame's specification (frame is 1-based). Depends on nothing but the path, the
/// environment's origin and the frame number, so any frame range gives the same frames.
/// Throws `InputError` for a pose that cannot be formed (look-at point at the camera).
FrameSpec frame_spec(const FlightPath& path, const Environment& env, int frame);

/// Every frame of the sequence.
std::vector<FrameSpec> frame_specs(const FlightPath& path, const Environment& env);

}  // namespace aeoss
