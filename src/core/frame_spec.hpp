#pragma once
/// Everything one frame needs, resolved from the flight path by `src/flight/`: time,
/// camera pose, field of view, conditions and sensor settings. Renderers read only
/// this, never the flight-path file.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/math.hpp"
#include "core/named.hpp"

namespace aeoss {

/// The sensor's station point: origin at the sensor, u along the boresight, v to the
/// right, w up (the seed's convention). Columns of `axes` are u, v, w in ENU.
struct Camera {
  dvec3 position{0.0};      ///< ENU metres about the scene origin
  dmat3 axes{1.0};          ///< columns: u (boresight), v (right), w (up), unit ENU vectors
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
  double day_night = 1.0;              ///< 1 full day, 0 full night
  dvec3 illumination{0.0, 0.0, 1.0};   ///< unit ENU vector toward the light
  double illumination_strength = 1.0;  ///< 0 (none) to 1 (full)
  Fog fog;
  double sky_tone = 0.0;  ///< tone where no face is seen
};

/// Frame 4 settings (see `src/sensor/sensor.hpp` for what each does and in which order).
/// Plain values: a flight path keys them over time, the command line overrides them, the
/// manifest and the tape record them. Nothing here depends on geometry; the one setting
/// given as an angle (a Gaussian's size) is turned into elements by Frame 4 from the
/// element size it is handed explicitly.
enum class KernelKind {
  weights,   ///< explicit weights, any odd width × height
  gaussian,  ///< two-dimensional Gaussian from its angular size of significant return
  uniform,   ///< equal weights over an odd width × height
};

struct TransferFunction {
  KernelKind kind = KernelKind::weights;
  int width = 1;   ///< elements (weights, uniform)
  int height = 1;  ///< elements (weights, uniform)
  std::vector<double> weights{
      1.0};  ///< row-major, width * height (weights); normalized by their sum
  double gaussian_width_arcmin = 0.0;   ///< horizontal size of significant return (gaussian)
  double gaussian_height_arcmin = 0.0;  ///< vertical size of significant return (gaussian)
  bool operator==(const TransferFunction&) const = default;
};

enum class NoiseModel {
  additive,          ///< the same deviation everywhere (FLIR)
  signal_dependent,  ///< deviation grows as the square root of the signal (LLLTV's photon noise)
};
enum class NoiseShape { gaussian, uniform };
enum class Polarity { white_hot, black_hot };

/// The names of the choices in files, on the command line, in the manifest and on
/// the tape (core/named.hpp).
inline constexpr Named<KernelKind> kernel_kind_names[] = {{KernelKind::weights, "weights"},
                                                          {KernelKind::gaussian, "gaussian"},
                                                          {KernelKind::uniform, "uniform"}};
inline constexpr Named<NoiseModel> noise_model_names[] = {
    {NoiseModel::additive, "additive"}, {NoiseModel::signal_dependent, "signal-dependent"}};
inline constexpr Named<NoiseShape> noise_shape_names[] = {{NoiseShape::gaussian, "gaussian"},
                                                          {NoiseShape::uniform, "uniform"}};
inline constexpr Named<Polarity> polarity_names[] = {{Polarity::white_hot, "white-hot"},
                                                     {Polarity::black_hot, "black-hot"}};
constexpr std::span<const Named<KernelKind>> names(KernelKind) { return kernel_kind_names; }
constexpr std::span<const Named<NoiseModel>> names(NoiseModel) { return noise_model_names; }
constexpr std::span<const Named<NoiseShape>> names(NoiseShape) { return noise_shape_names; }
constexpr std::span<const Named<Polarity>> names(Polarity) { return polarity_names; }

/// Automatic gain: the display range follows the scene's tone range (between two
/// percentiles), averaged over a window of the frame and the frames before it.
struct AutoGain {
  bool enabled = false;
  int window = 15;             ///< frames averaged (this one and window − 1 before it)
  double low_percent = 2.0;    ///< percentile mapped to black
  double high_percent = 98.0;  ///< percentile mapped to white
  bool operator==(const AutoGain&) const = default;
};

struct SensorSettings {
  std::string preset;  ///< name the settings started from
  TransferFunction transfer;
  std::vector<double> line_gains{1.0};  ///< sensitivity pattern, one gain per scan line, repeating
  std::vector<double> column_gains{1.0};  ///< optional pattern along the columns, repeating
  double noise_percent = 0.0;             ///< standard deviation in % of full scale (255)
  NoiseModel noise_model = NoiseModel::additive;
  NoiseShape noise_shape = NoiseShape::gaussian;
  double gain = 1.0;  ///< display = gain * signal + brightness
  double brightness = 0.0;
  AutoGain auto_gain;
  Polarity polarity = Polarity::white_hot;
  int bits = 8;  ///< display quantization
  bool operator==(const SensorSettings&) const = default;
};

/// How Frames 2 and 3 trade speed for accuracy.
enum class FogMode : std::uint8_t {
  exact,           ///< F = exp(−k·d) with the exact distance of every element
  per_span_linear  ///< exact at each span's ends, linear in between
};
inline constexpr Named<FogMode> fog_mode_names[] = {{FogMode::exact, "exact"},
                                                    {FogMode::per_span_linear, "per_span_linear"}};
constexpr std::span<const Named<FogMode>> names(FogMode) { return fog_mode_names; }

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
  /// Skip clusters and tree nodes whose bounds fall on elements already closed; the
  /// frames are the same either way (false: for comparison and timing).
  bool occlusion_culling = true;
};

struct FrameSpec {
  int frame = 1;             ///< 1-based frame number in its sequence
  double time = 0.0;         ///< seconds from the sequence start
  double flight_time = 0.0;  ///< the flight clock (time-lapse: faster than `time`), seconds
  Geodetic geodetic;         ///< camera position
  Camera camera;
  Attitude attitude;
  Conditions conditions;
  SensorSettings sensor;
  RenderSettings render;
  std::uint64_t seed = 1;
};

}  // namespace aeoss
