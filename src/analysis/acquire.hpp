#pragma once
/// Target acquisition: from which frame an operator can detect, recognize and identify
/// a target, by Johnson's criteria and the target transfer probability function.
/// docs/acquisition.md states the model with its sources; in short, per frame:
///
///  - slant range R: metres from the sensor to the centre of the target's bounds;
///  - critical dimension: given (metres), or the square root of the target's projected
///    area (the unoccluded pixels of its objects, analysis/truth.hpp) — Johnson's
///    convention; in elements D = metres / (R · θ), θ the element's angular size
///    (the mean of its horizontal and vertical sizes, radians), and in cycles at the
///    sampling limit D / 2;
///  - apparent contrast: the root-sum-square contrast of the target's elements against
///    a ring of background elements around it, √((μ_target − μ_ring)² + σ_target²) (the
///    mean difference and the target's own tonal variation, so that a target whose mean
///    matches its background but whose parts differ still shows), on the 0–255 tone
///    scale, after fog (`contrast_fog`) and after fog and the transfer function
///    (`contrast`). The target's elements are
///    its mask in the object image; the ring is the box around the mask grown by the
///    kernel's half size (so the transfer function's blur of the target stays out of it)
///    and then by max(3, ⌈√mask / 2⌉) elements, minus the inner box, within the frame;
///  - noise σ: the frame's noise deviation on the tone scale (noise % of 255; for
///    signal-dependent noise at the mean of the target's and the ring's levels);
///    SNR = contrast / σ (infinite without noise);
///  - resolvable frequency f_r (cycles per element, at most Nyquist 0.5): the lowest
///    frequency at which a bar pattern of the target's contrast fails to show, i.e.
///    where either  C_fog · M(f) < floor  (floor: one display level, 255 / 2^bits / gain)
///    or  C_fog · M(f) · √(n(f) · m) / σ < k  (k = `snr_threshold`, 3 by default), with
///    M the transfer function's MTF (the mean of horizontal and vertical, analysis/mtf.hpp),
///    n(f) = D / (2 f) the elements of one bar across the target (between 1 and D²) and
///    m = max(1, fps · eye_seconds) the frames the eye integrates (0.1 s by default): the
///    eye averages the noise over a bar and over its integration time, as the Night
///    Vision Laboratory's models assume. f_r = 0.5 when neither fails below Nyquist;
///  - resolvable cycles N = D · f_r;
///  - P = (N/N50)^E / (1 + (N/N50)^E), E = 2.7 + 0.7 · N/N50, for detection, recognition,
///    identification (N50 1.0, 4.0, 6.4 cycles by default).
/// A target with no element in view has N = 0 and P = 0.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/truth.hpp"
#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

struct AcquireTarget {
  std::string name;
  std::vector<std::uint32_t> ids;   ///< truth object ids (analysis/truth.hpp)
  double critical_dimension = 0.0;  ///< metres; 0: √(projected area)
  double n50[3] = {1.0, 4.0, 6.4};  ///< detection, recognition, identification, cycles
};

struct AcquireModel {
  double snr_threshold = 3.0;  ///< k: a bar shows when its integrated SNR reaches this
  double eye_seconds = 0.1;    ///< the eye's integration time
  double fps = 30.0;           ///< the sequence's frame rate
};

/// The target transfer probability function at N resolvable cycles.
double ttpf(double cycles, double n50);

struct AcquireSample {
  int frame = 0;
  double time = 0.0;
  double range = 0.0;  ///< metres
  double unoccluded_pixels = 0.0;
  double visible_fraction = 0.0;    ///< of the target's mask pixels over its unoccluded pixels
  std::uint64_t target_pixels = 0;  ///< mask elements
  std::uint64_t ring_pixels = 0;
  bool truncated = false;
  double critical_m = 0.0;
  double critical_elements = 0.0;
  double nyquist_cycles = 0.0;                      ///< critical_elements / 2
  double target_tone = 0.0, background_tone = 0.0;  ///< after fog and the transfer function
  double contrast_fog = 0.0;
  double contrast = 0.0;
  double noise = 0.0;                       ///< σ, tone levels
  double snr = 0.0;                         ///< contrast / noise; infinity without noise
  double floor = 0.0;                       ///< one display level, tone levels
  double resolvable_frequency = 0.0;        ///< cycles per element
  double cycles = 0.0;                      ///< N
  double probability[3] = {0.0, 0.0, 0.0};  ///< detection, recognition, identification
};

/// Resolvable frequency (see above); `mtf(f)` the transfer function's MTF.
double resolvable_frequency(double contrast_fog, double noise, double floor,
                            double critical_elements, double snr_threshold, double frames,
                            const std::function<double(double)>& mtf);

/// One frame's figures. `tones` is Frame 3's tone image (after fog), `face` its face
/// ids, `kernel` the frame's transfer function.
AcquireSample measure_target(const Environment& env, const TruthLegend& legend,
                             const AcquireTarget& target, const FrameSpec& spec,
                             const ToneImage& tones, const FaceIdImage& face,
                             const AcquireModel& model = {});

/// The first sample whose probability `task` (0 detection, 1 recognition, 2
/// identification) reaches 0.5, if any.
std::optional<std::size_t> first_at_half(const std::vector<AcquireSample>& samples, int task);

nlohmann::json sample_json(const AcquireSample& s);
/// CSV header and one row (no target column).
std::string sample_csv_header();
std::string sample_csv_row(const AcquireSample& s);

}  // namespace aeoss
