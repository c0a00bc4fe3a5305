#pragma once
/// Frame 4: from a tone image (the Video Assembler's output, 0–255 float) to the display
/// image of a sensor — the seed's operator directions that "tune" the model to a sensor
/// and its control settings. The steps, in the seed's order:
///
///  1. transfer function: each element becomes the weighted sum of the tones around it
///     (`sensor/kernel.hpp`: explicit weights, a Gaussian in arcminutes, uniform);
///  2. sensor sensitivity pattern: element (x, y) is multiplied by
///     `line_gains[y % N] * column_gains[x % M]` (detectors scanning groups of lines;
///     optionally of columns);
///  3. noise, after the transfer function (`sensor/noise.hpp`): additive or
///     signal-dependent, Gaussian or uniform, keyed by (seed, frame, pixel);
///  4. gain and brightness, `gain * signal + brightness`, clipped to pure black (0) and
///     pure white (255) — the seed's thresholding. With automatic gain the signal is
///     first mapped by the scene's smoothed tone range (`sensor/auto_gain.hpp`), then
///     `gain` and `brightness` apply on top of it (1 and 0 leave the automatic mapping);
///  5. quantization to `bits` bits: level = min(floor(value / 255 * 2^bits), 2^bits − 1),
///     2^bits equally wide bins over 0–255, pure white in the top level for any bits;
///  6. polarity: black-hot displays the top level minus the level, the white-hot
///     (default) levels mirrored exactly.
///
/// Frame 4 sees only images and settings, never geometry: what it needs of the frame
/// (the element's angular size for a Gaussian, the noise key, the smoothed tone range)
/// is handed in as a `SensorFrame`. Free functions, no hidden state.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/image.hpp"
#include "sensor/auto_gain.hpp"
#include "sensor/kernel.hpp"

namespace aeoss {

/// A quantized display image: levels 0 .. 2^bits − 1.
struct DisplayImage {
  Image<std::uint16_t> levels;
  int bits = 8;
  /// The level as an 8-bit display value (full range 0–255).
  [[nodiscard]] std::uint8_t display8(std::size_t i) const;
  /// The level as a 16-bit display value (full range 0–65535).
  [[nodiscard]] std::uint16_t display16(std::size_t i) const;
};

/// What Frame 4 needs of one frame besides its tones and settings.
struct SensorFrame {
  ElementSize element;     ///< angular size of one element (for a Gaussian in arcminutes)
  std::uint64_t seed = 1;  ///< noise seed
  int frame = 1;           ///< noise key, 1-based
  /// The smoothed tone range for automatic gain; when absent, this frame's own range.
  std::optional<ToneRange> auto_range;
};

/// The element size of a camera: its fields of view over its resolution, arcminutes.
ElementSize element_size(const Camera& camera);
/// The element size, seed and frame number of a frame (no automatic-gain range).
SensorFrame sensor_frame(const FrameSpec& spec);

/// Checks that settings are usable (odd kernel sides, positive weight sum, gains ≥ 0,
/// noise ≥ 0, 1 ≤ bits ≤ 16, a window of at least one frame, percentiles in order);
/// with an element size, also that a Gaussian fits in `max_kernel_side` elements.
/// Returns what is wrong, or an empty string.
std::string validate(const SensorSettings& settings, ElementSize element = {});

void apply_sensitivity_pattern(ToneImage& image, const std::vector<double>& line_gains,
                               const std::vector<double>& column_gains = {1.0});
DisplayImage quantize(const ToneImage& image, double gain, double brightness, int bits,
                      Polarity polarity = Polarity::white_hot);

/// All of Frame 4 with one frame's settings.
DisplayImage run_frame4(const ToneImage& tones, const SensorSettings& settings,
                        const SensorFrame& frame);

/// The seed's 5×5 transfer-function weights (its figure 7); they sum to 100.
const std::vector<double>& seed_5x5_weights();
/// The seed's eight-detector sensitivity pattern, as fractions.
const std::vector<double>& seed_sensitivity_pattern();

/// Named settings:
///  - `visual`: none of Frame 4's effects (the seed's figure 6);
///  - `flir`: the seed's figure 7 — its 5×5 weights, 25 % additive Gaussian noise, the
///    eight-detector pattern 70/75/100/85/70/95/100/95 %;
///  - `llltv`: the 5×5 weights, 10 % signal-dependent Gaussian noise, no pattern
///    ("there is no physical basis for this effect in the television system").
///    The issue spells it `lllltv`; both spellings name this preset.
/// Returns false for an unknown name.
bool sensor_preset(std::string_view name, SensorSettings& out);
/// The preset names, for messages.
std::vector<std::string_view> sensor_preset_names();
/// The same joined by ", " ("visual, flir, llltv"), for messages and help text.
std::string known_preset_names();

/// The names in the tables of core/frame_spec.hpp.
std::string_view to_string(KernelKind kind);
std::string_view to_string(NoiseModel model);
std::string_view to_string(NoiseShape shape);
std::string_view to_string(Polarity polarity);

}  // namespace aeoss
