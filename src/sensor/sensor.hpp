#pragma once
/// Frame 4: from a tone image (the Video Assembler's output, 0–255 float) to the display
/// image of a sensor. The steps, in the seed's order:
///
///  1. transfer function: each element becomes the weighted sum of the tones around it
///     (an odd-sized kernel of explicit weights, normalized by their sum; image edges
///     are extended by repeating the border element);
///  2. sensor sensitivity pattern: scan line y is multiplied by `line_gains[y % N]`;
///  3. noise, after the transfer function: Gaussian, standard deviation `noise_percent`
///     of full scale (255), drawn from a counter-based generator keyed by
///     (seed, frame, pixel), so it is independent of threads and frame order;
///  4. gain and brightness, `gain * signal + brightness`, clipped to pure black (0) and
///     pure white (255) — the seed's thresholding;
///  5. quantization to `bits` bits: level = floor(value / 256 * 2^bits).
///
/// Free functions, no hidden state: each takes what it uses.
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

/// A quantized display image: levels 0 .. 2^bits − 1.
struct DisplayImage {
  Image<std::uint16_t> levels;
  int bits = 8;
  /// The level as an 8-bit display value (full range 0–255).
  [[nodiscard]] std::uint8_t display8(std::size_t i) const;
};

/// Checks that settings are usable (odd kernel sides, positive weight sum, gains ≥ 0,
/// noise ≥ 0, 1 ≤ bits ≤ 16); returns what is wrong, or an empty string.
std::string validate(const SensorSettings& settings);

ToneImage apply_transfer_function(const ToneImage& in, int kernel_width, int kernel_height,
                                  const std::vector<double>& weights);
void apply_sensitivity_pattern(ToneImage& image, const std::vector<double>& line_gains);
void add_noise(ToneImage& image, double noise_percent, std::uint64_t seed, int frame);
DisplayImage quantize(const ToneImage& image, double gain, double brightness, int bits);

/// All of Frame 4 with one frame's settings.
DisplayImage run_frame4(const ToneImage& tones, const SensorSettings& settings,
                        std::uint64_t seed, int frame);

/// The seed's 5×5 transfer-function weights (its figure 7); they sum to 100.
const std::vector<double>& seed_5x5_weights();
/// The seed's eight-detector sensitivity pattern, as fractions.
const std::vector<double>& seed_sensitivity_pattern();

/// Named settings: `visual` (none of Frame 4's effects), `flir` (the seed's figure 7:
/// its 5×5 weights, 25 % noise, the eight-detector pattern), `llltv` (the 5×5 weights,
/// 10 % noise, no pattern). Returns false for an unknown name.
bool sensor_preset(std::string_view name, SensorSettings& out);
/// The preset names, for messages.
std::vector<std::string_view> sensor_preset_names();

}  // namespace aeoss
