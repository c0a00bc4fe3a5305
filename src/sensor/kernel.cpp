#include "sensor/kernel.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace aeoss {

namespace {

/// Sums kernel taps over N consecutive outputs from the kernel's padded input lines
/// (`rows[j]` is line y − ry + j, already extended at both ends). Each tap is one
/// fused multiply-add, taps in the same order for every element, so the result does
/// not depend on the block an element falls in or on the instruction set (std::fma is
/// exactly rounded whether the machine has FMA or not; this portable path runs only
/// where AVX2 and FMA are missing).
template <int N>
[[gnu::always_inline]] inline void direct_block(const float* const* rows, const Kernel& k, int x0,
                                                float* out) {
  float acc[N] = {};
  for (int j = 0; j < k.height; ++j) {
    const float* src = rows[j] + x0;
    const float* w = k.weights.data() + static_cast<std::size_t>(j * k.width);
    for (int i = 0; i < k.width; ++i) {
      const float wi = w[i];
      for (int t = 0; t < N; ++t) acc[t] = std::fma(wi, src[i + t], acc[t]);
    }
  }
  std::copy(acc, acc + N, out + x0);
}

[[gnu::always_inline]] inline void direct_tail(const float* const* rows, const Kernel& k, int x0,
                                               int x1, float* out) {
  for (int x = x0; x < x1; ++x) {
    float acc = 0.0f;
    for (int j = 0; j < k.height; ++j) {
      const float* src = rows[j] + x;
      const float* w = k.weights.data() + static_cast<std::size_t>(j * k.width);
      for (int i = 0; i < k.width; ++i) acc = std::fma(w[i], src[i], acc);
    }
    out[x] = acc;
  }
}

void direct_line(const float* const* rows, const Kernel& k, int width, float* out) {
  constexpr int block = 32;
  int x = 0;
  for (; x + block <= width; x += block) direct_block<block>(rows, k, x, out);
  direct_tail(rows, k, x, width, out);
}

/// The same with AVX2 and FMA: 32 outputs at a time in four registers, the same
/// fused multiply-adds (exactly rounded, so identical to std::fma on any machine).
__attribute__((target("avx2,fma"))) void direct_line_avx2(const float* const* rows, const Kernel& k,
                                                          int width, float* out) {
  int x = 0;
  for (; x + 32 <= width; x += 32) {
    __m256 a0 = _mm256_setzero_ps(), a1 = a0, a2 = a0, a3 = a0;
    for (int j = 0; j < k.height; ++j) {
      const float* src = rows[j] + x;
      const float* w = k.weights.data() + static_cast<std::size_t>(j * k.width);
      for (int i = 0; i < k.width; ++i) {
        const __m256 wi = _mm256_set1_ps(w[i]);
        a0 = _mm256_fmadd_ps(wi, _mm256_loadu_ps(src + i), a0);
        a1 = _mm256_fmadd_ps(wi, _mm256_loadu_ps(src + i + 8), a1);
        a2 = _mm256_fmadd_ps(wi, _mm256_loadu_ps(src + i + 16), a2);
        a3 = _mm256_fmadd_ps(wi, _mm256_loadu_ps(src + i + 24), a3);
      }
    }
    _mm256_storeu_ps(out + x, a0);
    _mm256_storeu_ps(out + x + 8, a1);
    _mm256_storeu_ps(out + x + 16, a2);
    _mm256_storeu_ps(out + x + 24, a3);
  }
  direct_tail(rows, k, x, width, out);
}

/// The separable pass: down the columns over the padded width, then along the line.
__attribute__((target_clones("avx2", "default"))) void separable_line(const float* const* rows,
                                                                      const Kernel& k, int width,
                                                                      float* column_sums,
                                                                      float* out) {
  const int padded = width + 2 * (k.width / 2);
  std::fill(column_sums, column_sums + padded, 0.0f);
  for (int j = 0; j < k.height; ++j) {
    const float cj = k.column[static_cast<std::size_t>(j)];
    const float* src = rows[j];
    for (int x = 0; x < padded; ++x) column_sums[x] += cj * src[x];
  }
  std::fill(out, out + width, 0.0f);
  for (int i = 0; i < k.width; ++i) {
    const float ri = k.row[static_cast<std::size_t>(i)];
    const float* src = column_sums + i;
    for (int x = 0; x < width; ++x) out[x] += ri * src[x];
  }
}

bool odd_side(int n) { return n >= 1 && n <= max_kernel_side && n % 2 == 1; }

std::vector<float> gaussian_factor(int support, double size_arcmin, double element_arcmin) {
  const double sigma = size_arcmin / 4.0;  // the size of significant return spans ±2σ
  const int r = support / 2;
  std::vector<double> w(static_cast<std::size_t>(support));
  for (int i = -r; i <= r; ++i) {
    const double a = i * element_arcmin / sigma;
    w[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * a * a);
  }
  const double sum = std::accumulate(w.begin(), w.end(), 0.0);
  std::vector<float> f(w.size());
  std::transform(w.begin(), w.end(), f.begin(),
                 [sum](double v) { return static_cast<float>(v / sum); });
  return f;
}

Kernel outer_product(std::vector<float> column, std::vector<float> row) {
  Kernel k;
  k.width = static_cast<int>(row.size());
  k.height = static_cast<int>(column.size());
  k.weights.resize(row.size() * column.size());
  for (std::size_t j = 0; j < column.size(); ++j)
    for (std::size_t i = 0; i < row.size(); ++i) k.weights[j * row.size() + i] = column[j] * row[i];
  k.row = std::move(row);
  k.column = std::move(column);
  return k;
}

}  // namespace

int gaussian_support(double size_arcmin, double element_arcmin) {
  // A hair below an integer ratio still counts as that integer (0.375′ × 8 = 3′ exactly).
  const int n = std::max(1, static_cast<int>(std::ceil(size_arcmin / element_arcmin - 1e-9)));
  return n % 2 == 1 ? n : n + 1;
}

std::string validate(const TransferFunction& t, ElementSize e) {
  switch (t.kind) {
    case KernelKind::weights: {
      if (!odd_side(t.width) || !odd_side(t.height))
        return "the transfer-function kernel must have odd width and height (1 to " +
               std::to_string(max_kernel_side) + ")";
      if (t.weights.size() != static_cast<std::size_t>(t.width * t.height))
        return "the kernel has " + std::to_string(t.weights.size()) + " weights, expected " +
               std::to_string(t.width * t.height);
      for (double w : t.weights)
        if (!std::isfinite(w)) return "the kernel's weights must be finite";
      if (!(std::accumulate(t.weights.begin(), t.weights.end(), 0.0) > 0.0))
        return "the kernel's weights must have a positive sum";
      return {};
    }
    case KernelKind::uniform:
      if (!odd_side(t.width) || !odd_side(t.height))
        return "a uniform kernel must have odd width and height (1 to " +
               std::to_string(max_kernel_side) + ")";
      return {};
    case KernelKind::gaussian: {
      if (!(t.gaussian_width_arcmin > 0.0) || !(t.gaussian_height_arcmin > 0.0) ||
          !std::isfinite(t.gaussian_width_arcmin) || !std::isfinite(t.gaussian_height_arcmin))
        return "a Gaussian's size of significant return must be positive arcminutes";
      if (e.horizontal_arcmin > 0.0 && e.vertical_arcmin > 0.0 &&
          (gaussian_support(t.gaussian_width_arcmin, e.horizontal_arcmin) > max_kernel_side ||
           gaussian_support(t.gaussian_height_arcmin, e.vertical_arcmin) > max_kernel_side))
        return "the Gaussian covers more than " + std::to_string(max_kernel_side) +
               " elements at this field of view and resolution";
      return {};
    }
  }
  return "unknown kernel kind";
}

Kernel kernel_from_weights(int width, int height, const std::vector<double>& weights) {
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  // Separable when every weight is column[j] * row[i], taken through the largest weight.
  std::size_t peak = 0;
  for (std::size_t n = 0; n < weights.size(); ++n)
    if (std::abs(weights[n]) > std::abs(weights[peak])) peak = n;
  const auto w = static_cast<std::size_t>(width);
  const std::size_t pr = peak / w, pc = peak % w;
  std::vector<double> col(static_cast<std::size_t>(height)), row(w);
  for (std::size_t j = 0; j < col.size(); ++j) col[j] = weights[j * w + pc];
  for (std::size_t i = 0; i < w; ++i) row[i] = weights[pr * w + i] / weights[peak];
  bool separable = width > 1 && height > 1;
  const double tolerance = 1e-12 * std::abs(weights[peak]);
  for (std::size_t j = 0; separable && j < col.size(); ++j)
    for (std::size_t i = 0; i < w; ++i)
      if (std::abs(weights[j * w + i] - col[j] * row[i]) > tolerance) separable = false;
  const double col_sum = std::accumulate(col.begin(), col.end(), 0.0);
  const double row_sum = std::accumulate(row.begin(), row.end(), 0.0);
  if (separable && col_sum != 0.0 && row_sum != 0.0) {
    std::vector<float> c(col.size()), r(row.size());
    std::transform(col.begin(), col.end(), c.begin(),
                   [&](double v) { return static_cast<float>(v / col_sum); });
    std::transform(row.begin(), row.end(), r.begin(),
                   [&](double v) { return static_cast<float>(v / row_sum); });
    return outer_product(std::move(c), std::move(r));
  }
  Kernel k;
  k.width = width;
  k.height = height;
  k.weights.resize(weights.size());
  std::transform(weights.begin(), weights.end(), k.weights.begin(),
                 [sum](double v) { return static_cast<float>(v / sum); });
  return k;
}

Kernel make_kernel(const TransferFunction& t, ElementSize e) {
  switch (t.kind) {
    case KernelKind::weights:
      return kernel_from_weights(t.width, t.height, t.weights);
    case KernelKind::uniform:
      return outer_product(std::vector<float>(static_cast<std::size_t>(t.height),
                                              1.0f / static_cast<float>(t.height)),
                           std::vector<float>(static_cast<std::size_t>(t.width),
                                              1.0f / static_cast<float>(t.width)));
    case KernelKind::gaussian: {
      const int w = gaussian_support(t.gaussian_width_arcmin, e.horizontal_arcmin);
      const int h = gaussian_support(t.gaussian_height_arcmin, e.vertical_arcmin);
      return outer_product(gaussian_factor(h, t.gaussian_height_arcmin, e.vertical_arcmin),
                           gaussian_factor(w, t.gaussian_width_arcmin, e.horizontal_arcmin));
    }
  }
  return {};
}

LineConvolver::LineConvolver(const ToneImage& in, const Kernel& k, bool allow_separable)
    : in_(in),
      k_(k),
      separable_(allow_separable && k.separable()),
      padded_width_(in.width + 2 * (k.width / 2)),
      ring_(static_cast<std::size_t>(k.height) * static_cast<std::size_t>(padded_width_)),
      held_(static_cast<std::size_t>(k.height), std::numeric_limits<int>::min()),
      rows_(static_cast<std::size_t>(k.height)),
      column_sums_(separable_ ? static_cast<std::size_t>(padded_width_) : 0) {}

void LineConvolver::line(int y, float* out) {
  const int rx = k_.width / 2, ry = k_.height / 2;
  // Input line y − ry + j, extended at both ends, from a ring of kernel-height lines.
  for (int j = 0; j < k_.height; ++j) {
    const int wanted = y - ry + j;
    const auto slot = static_cast<std::size_t>(((wanted % k_.height) + k_.height) % k_.height);
    float* dst = ring_.data() + slot * static_cast<std::size_t>(padded_width_);
    if (held_[slot] != wanted) {
      const float* src = in_.row(std::clamp(wanted, 0, in_.height - 1));
      std::fill(dst, dst + rx, src[0]);
      std::copy(src, src + in_.width, dst + rx);
      std::fill(dst + rx + in_.width, dst + padded_width_, src[in_.width - 1]);
      held_[slot] = wanted;
    }
    rows_[static_cast<std::size_t>(j)] = dst;
  }
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (separable_)
    separable_line(rows_.data(), k_, in_.width, column_sums_.data(), out);
  else if (avx2)
    direct_line_avx2(rows_.data(), k_, in_.width, out);
  else
    direct_line(rows_.data(), k_, in_.width, out);
}

ToneImage convolve_direct(const ToneImage& in, const Kernel& k) {
  ToneImage out(in.width, in.height);
  LineConvolver c(in, k, false);
  for (int y = 0; y < in.height; ++y) c.line(y, out.row(y));
  return out;
}

ToneImage convolve(const ToneImage& in, const Kernel& k) {
  ToneImage out(in.width, in.height);
  LineConvolver c(in, k);
  for (int y = 0; y < in.height; ++y) c.line(y, out.row(y));
  return out;
}

}  // namespace aeoss
