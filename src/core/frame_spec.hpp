#pragma once
/// Everything one frame needs, resolved from the flight path by `src/flight/`: time,
/// camera pose, field of view, conditions and sensor settings. Renderers read only
/// this, never the flight-path file.
#include <cstdint>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/math.hpp"

namespace aeoss {

/// The sensor's station point: origin at the sensor, u along the boresight, v to the
/// right, w up (the seed's convention). Columns of `axes` are u, v, w in ENU.
struct Camera {
  dvec3 position{0.0};  ///< ENU metres about the scene origin
  dmat3 axes{1.0};      ///< columns: u (boresight), v (right), w (up), unit ENU vectors
  double tan_half_h = 0.0;  ///< tangent of half the horizontal field of view
  double tan_half_v = 0.0;  ///< tangent of half the vertical field of view
  int width = 0;            ///< elements per scan line
  int height = 0;           ///< scan lines
  double near = 0.1;        ///< near clipping distance along u, metres
};

/// Heading clockwise from north, pitch up from the horizon, roll right-wing-down; degrees.
struct Attitude {
  double heading = 0.0;
  double pitch = 0.0;
  double roll = 0.0;
};

struct Fog {
  double tone = 0.0;           ///< the tone everything fades toward, 0–255
  double half_distance = 0.0;  ///< metres of 50 % contrast reduction; infinity: no fog
};

struct Conditions {
  double day_night = 1.0;            ///< 1 full day, 0 full night
  dvec3 illumination{0.0, 0.0, 1.0};  ///< unit ENU vector toward the light
  double illumination_strength = 1.0;  ///< 0 (none) to 1 (full)
  Fog fog;
  double sky_tone = 0.0;             ///< tone where no face is seen
};

/// Frame 4 settings. The transfer function is an odd-sized kernel of explicit weights
/// (normalized by their sum when applied).
struct SensorSettings {
  std::string preset;                 ///< name the settings started from
  int kernel_width = 1;
  int kernel_height = 1;
  std::vector<double> kernel{1.0};    ///< row-major weights, kernel_width * kernel_height
  std::vector<double> line_gains{1.0};  ///< sensitivity pattern, one gain per line, repeating
  double noise_percent = 0.0;         ///< Gaussian noise, standard deviation in % of full scale
  double gain = 1.0;                  ///< display = gain * signal + brightness
  double brightness = 0.0;
  int bits = 8;                       ///< display quantization
};

/// How Frames 2 and 3 trade speed for accuracy.
enum class FogMode : std::uint8_t {
  exact,           ///< F = exp(−k·d) with the exact distance of every element
  per_span_linear  ///< exact at each span's ends, linear in between
};

struct RenderSettings {
  bool antialias = true;  ///< area-coverage edges; false: point samples at element centres
  FogMode fog = FogMode::exact;
  bool curvature = true;  ///< interpolate tones from vertex normals where a face has them
  /// Objects whose projected size (bounding-sphere diameter, elements) is below this
  /// are dropped; negative: a quarter of the transfer function's width.
  double min_object_pixels = -1.0;
  /// Clusters the priority list cannot order are resolved by depth along spans.
  bool resolve_depth = true;
  /// Order solids by the separating-plane tree; false: by centroid distance alone (the
  /// seed's simplest priority, kept for comparison).
  bool priority_tree = true;
};

struct FrameSpec {
  int frame = 1;        ///< 1-based frame number in its sequence
  double time = 0.0;    ///< seconds from the sequence start
  double flight_time = 0.0;  ///< the flight clock (time-lapse: faster than `time`), seconds
  Geodetic geodetic;    ///< camera position
  Camera camera;
  Attitude attitude;
  Conditions conditions;
  SensorSettings sensor;
  RenderSettings render;
  std::uint64_t seed = 1;
};

}  // namespace aeoss
