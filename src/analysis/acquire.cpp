#include "analysis/acquire.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/mtf.hpp"
#include "sensor/kernel.hpp"
#include "sensor/sensor.hpp"

namespace aeoss {

double ttpf(double cycles, double n50) {
  if (!(cycles > 0.0)) return 0.0;
  const double x = cycles / n50;
  const double e = 2.7 + 0.7 * x;
  const double p = std::pow(x, e);
  return std::isinf(p) ? 1.0 : p / (1.0 + p);
}

double resolvable_frequency(double contrast_fog, double noise, double floor,
                            double critical_elements, double snr_threshold, double frames,
                            const std::function<double(double)>& mtf) {
  const double d = critical_elements;
  if (!(d > 0.0) || !(contrast_fog > 0.0)) return 0.0;
  auto shows = [&](double f) {
    const double modulation = contrast_fog * mtf(f);
    if (modulation < floor) return false;
    if (noise <= 0.0) return true;
    const double bar =
        f > 0.0 ? std::clamp(d / (2.0 * f), 1.0, std::max(1.0, d * d)) : std::max(1.0, d * d);
    return modulation * std::sqrt(bar * std::max(1.0, frames)) / noise >= snr_threshold;
  };
  if (!shows(0.0)) return 0.0;
  // The first failure on a grid of 1/1000 of Nyquist, then bisection to 1e-9.
  constexpr int steps = 1000;
  double ok = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double f = 0.5 * i / steps;
    if (!shows(f)) {
      double lo = ok, hi = f;
      while (hi - lo > 1e-9) {
        const double mid = 0.5 * (lo + hi);
        (shows(mid) ? lo : hi) = mid;
      }
      return lo;
    }
    ok = f;
  }
  return 0.5;
}

AcquireSample measure_target(const Environment& env, const TruthLegend& legend,
                             const AcquireTarget& target, const FrameSpec& spec,
                             const ToneImage& tones, const FaceIdImage& face,
                             const AcquireModel& model) {
  AcquireSample s;
  s.frame = spec.frame;
  s.time = spec.time;
  const Camera& camera = spec.camera;
  std::vector<std::uint32_t> parts;
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  std::vector<char> is_target(legend.objects.size() + 1, 0);
  for (std::uint32_t id : target.ids) {
    const TruthObject& o = legend.objects[id - 1];
    parts.insert(parts.end(), o.parts.begin(), o.parts.end());
    lo = glm::min(lo, o.bounds_min);
    hi = glm::max(hi, o.bounds_max);
    is_target[id] = 1;
  }
  const Footprint print = footprint(env, parts, camera, &legend.convex_part);
  s.unoccluded_pixels = print.pixels;
  s.truncated = print.truncated;
  s.range = glm::length(0.5 * (lo + hi) - camera.position);

  // The target's mask and its box.
  const int w = camera.width, h = camera.height;
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  std::vector<char> mask(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned f = face.at(x, y);
      if (f == no_face || !is_target[legend.id_of(env, f)]) continue;
      mask[face.index(x, y)] = 1;
      ++s.target_pixels;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  s.visible_fraction =
      print.pixels > 0.0 ? std::min(1.0, static_cast<double>(s.target_pixels) / print.pixels) : 0.0;

  const ElementSize element = element_size(camera);
  constexpr double radians_per_arcmin = M_PI / (180.0 * 60.0);
  const double theta =
      0.5 * (element.horizontal_arcmin + element.vertical_arcmin) * radians_per_arcmin;
  if (target.critical_dimension > 0.0) {
    s.critical_m = target.critical_dimension;
    s.critical_elements = s.critical_m / (s.range * theta);
  } else {
    s.critical_elements = std::sqrt(print.pixels);
    s.critical_m = s.critical_elements * s.range * theta;
  }
  s.nyquist_cycles = s.critical_elements / 2.0;

  const Kernel kernel = make_kernel(spec.sensor.transfer, element);
  const SensorSettings& z = spec.sensor;
  s.floor = 255.0 / std::pow(2.0, z.bits) / (z.gain > 0.0 ? z.gain : 1.0);
  if (s.target_pixels > 0) {
    const ToneImage blurred = convolve(tones, kernel);
    const int reach = std::max(kernel.width, kernel.height) / 2;
    const int grow = std::max(
        3, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(s.target_pixels)) / 2.0)));
    const int ix0 = x0 - reach, ix1 = x1 + reach, iy0 = y0 - reach, iy1 = y1 + reach;
    const int ox0 = std::max(0, ix0 - grow), ox1 = std::min(w - 1, ix1 + grow);
    const int oy0 = std::max(0, iy0 - grow), oy1 = std::min(h - 1, iy1 + grow);
    double t_fog = 0.0, t_tf = 0.0, b_fog = 0.0, b_tf = 0.0, t_fog2 = 0.0, t_tf2 = 0.0;
    for (int y = oy0; y <= oy1; ++y)
      for (int x = ox0; x <= ox1; ++x) {
        const std::size_t i = face.index(x, y);
        if (mask[i]) {
          const double a = tones.pixels[i], b = blurred.pixels[i];
          t_fog += a;
          t_tf += b;
          t_fog2 += a * a;
          t_tf2 += b * b;
        } else if (x < ix0 || x > ix1 || y < iy0 || y > iy1) {
          b_fog += tones.pixels[i];
          b_tf += blurred.pixels[i];
          ++s.ring_pixels;
        }
      }
    const auto nt = static_cast<double>(s.target_pixels);
    if (s.ring_pixels > 0) {
      const auto nb = static_cast<double>(s.ring_pixels);
      s.target_tone = t_tf / nt;
      s.background_tone = b_tf / nb;
      // Root-sum-square contrast: the mean difference and the target's own variation.
      auto rss = [&](double sum, double sum2, double background) {
        const double mean = sum / nt;
        const double variance = std::max(0.0, sum2 / nt - mean * mean);
        return std::sqrt((mean - background) * (mean - background) + variance);
      };
      s.contrast_fog = rss(t_fog, t_fog2, b_fog / nb);
      s.contrast = rss(t_tf, t_tf2, s.background_tone);
    }
  }
  s.noise = z.noise_percent / 100.0 * 255.0;
  if (z.noise_model == NoiseModel::signal_dependent)
    s.noise *= std::sqrt(std::max(0.0, 0.5 * (s.target_tone + s.background_tone)) / 255.0);
  s.snr = s.noise > 0.0 ? s.contrast / s.noise : std::numeric_limits<double>::infinity();
  s.resolvable_frequency = resolvable_frequency(
      s.contrast_fog, s.noise, s.floor, s.critical_elements, model.snr_threshold,
      model.fps * model.eye_seconds,
      [&](double f) { return 0.5 * (kernel_mtf(kernel, f, true) + kernel_mtf(kernel, f, false)); });
  s.cycles = s.critical_elements * s.resolvable_frequency;
  for (int k = 0; k < 3; ++k) s.probability[k] = ttpf(s.cycles, target.n50[k]);
  return s;
}

std::optional<std::size_t> first_at_half(const std::vector<AcquireSample>& samples, int task) {
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].probability[task] >= 0.5) return i;
  return std::nullopt;
}

namespace {
nlohmann::json finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

nlohmann::json sample_json(const AcquireSample& s) {
  return {{"frame", s.frame},
          {"time", s.time},
          {"range", s.range},
          {"unoccluded_pixels", s.unoccluded_pixels},
          {"target_pixels", s.target_pixels},
          {"ring_pixels", s.ring_pixels},
          {"visible_fraction", s.visible_fraction},
          {"truncated", s.truncated},
          {"critical_m", s.critical_m},
          {"critical_elements", s.critical_elements},
          {"nyquist_cycles", s.nyquist_cycles},
          {"target_tone", s.target_tone},
          {"background_tone", s.background_tone},
          {"contrast_fog", s.contrast_fog},
          {"contrast", s.contrast},
          {"noise", s.noise},
          {"snr", finite(s.snr)},
          {"floor", s.floor},
          {"resolvable_frequency", s.resolvable_frequency},
          {"cycles", s.cycles},
          {"p_detection", s.probability[0]},
          {"p_recognition", s.probability[1]},
          {"p_identification", s.probability[2]}};
}

std::string sample_csv_header() {
  return "frame,time,range,unoccluded_pixels,target_pixels,visible_fraction,truncated,"
         "critical_m,critical_elements,nyquist_cycles,contrast_fog,contrast,noise,snr,"
         "resolvable_frequency,cycles,p_detection,p_recognition,p_identification";
}

std::string sample_csv_row(const AcquireSample& s) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", s.frame, s.time,
                     s.range, s.unoccluded_pixels, s.target_pixels, s.visible_fraction,
                     s.truncated ? 1 : 0, s.critical_m, s.critical_elements, s.nyquist_cycles,
                     s.contrast_fog, s.contrast, s.noise, s.snr, s.resolvable_frequency, s.cycles,
                     s.probability[0], s.probability[1], s.probability[2]);
}

}  // namespace aeoss
