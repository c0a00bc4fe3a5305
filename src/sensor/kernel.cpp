#include "sensor/kernel.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace aeoss {

namespace {

// The full two-dimensional sum (`FullSum` in kernel.hpp) runs in two stages, the same
// on every path:
//   1. per distinct kernel column c, down the folded input lines:
//      col_c[m] = Σ_j w[j][c] · line_j[m], j ascending, each tap one fused multiply-add
//      starting from zero, where line_j = rows[j] + rows[height − 1 − j] when the kernel
//      is symmetric top to bottom (the middle line alone), and rows[j] otherwise;
//   2. along the line: out[x] = Σ_i col_{c(i)}[x + i], i ascending, where c(i) is the
//      distinct column of kernel column i (c(i) = c(width − 1 − i) when the kernel is
//      symmetric left to right).
// The seed's 5 × 5 weights are symmetric both ways: 9 multiply-adds and 6 additions per
// element instead of 25 multiply-adds. Stage 1 reads every input element once per group
// of up to eight columns and keeps the sums in registers. std::fma is exactly rounded
// whether the machine has FMA or not, so the portable path (for machines without AVX2
// and FMA, and for the ends of lines) gives the same values as the vector paths.

[[gnu::always_inline]] inline float folded(const float* const* rows, const FullSum& f, int j,
                                           int m) {
  return f.fold && j != f.height - 1 - j ? rows[j][m] + rows[f.height - 1 - j][m] : rows[j][m];
}

void columns_portable(const float* const* rows, const FullSum& f, int c0, int c1, int m0, int m1,
                      float* cols, std::size_t stride) {
  for (int c = c0; c < c1; ++c) {
    float* col = cols + static_cast<std::size_t>(c) * stride;
    for (int m = m0; m < m1; ++m) {
      float acc = 0.0f;
      for (int j = 0; j < f.lines; ++j)
        acc = std::fma(f.weights[static_cast<std::size_t>(j * f.columns + c)],
                       folded(rows, f, j, m), acc);
      col[m] = acc;
    }
  }
}

/// Where stage 2 reads each kernel column's sums: the distinct column's line, shifted
/// by the column's place in the kernel.
std::array<const float*, max_kernel_side> column_taps(const float* cols, std::size_t stride,
                                                      const FullSum& f) {
  std::array<const float*, max_kernel_side> tap{};
  for (int i = 0; i < f.width; ++i)
    tap[static_cast<std::size_t>(i)] =
        cols + static_cast<std::size_t>(f.column_of[static_cast<std::size_t>(i)]) * stride + i;
  return tap;
}

void sum_columns_portable(const float* cols, std::size_t stride, const FullSum& f, int x0, int x1,
                          float* out) {
  const auto tap = column_taps(cols, stride, f);
  for (int x = x0; x < x1; ++x) {
    float acc = tap[0][x];
    for (int i = 1; i < f.width; ++i) acc += tap[static_cast<std::size_t>(i)][x];
    out[x] = acc;
  }
}

/// The column sums beyond the ends of the line: the image's border elements repeat, so
/// the sums over them repeat too.
void extend_columns(float* cols, std::size_t stride, const FullSum& f, int width) {
  const int r = f.width / 2;
  for (int c = 0; c < f.columns; ++c) {
    float* col = cols + static_cast<std::size_t>(c) * stride;
    std::fill(col, col + r, col[r]);
    std::fill(col + r + width, col + 2 * r + width, col[r + width - 1]);
  }
}

/// Stage 1 for a group of up to eight distinct columns: one instantiation per group
/// size and instruction set, indexed by the size less one.
using ColumnGroup = void (*)(const float* const* rows, const FullSum& f, int c0, int count,
                             float* cols, std::size_t stride);
using ColumnGroups = std::array<ColumnGroup, 8>;

/// Stage 1 over every distinct column, then the sums extended beyond the line's ends.
void all_columns(const ColumnGroups& groups, const float* const* rows, const FullSum& f, int width,
                 float* cols, std::size_t stride) {
  for (int c0 = 0; c0 < f.columns; c0 += 8)
    groups[static_cast<std::size_t>(std::min(8, f.columns - c0) - 1)](rows, f, c0, width,
                                                                      cols + f.width / 2, stride);
  extend_columns(cols, stride, f, width);
}

void direct_line(const float* const* rows, const FullSum& f, int width, float* cols,
                 std::size_t stride, float* out) {
  columns_portable(rows, f, 0, f.columns, 0, width, cols + f.width / 2, stride);
  extend_columns(cols, stride, f, width);
  sum_columns_portable(cols, stride, f, 0, width, out);
}

// GCC 12 warns inside its own AVX-512 intrinsics (their undefined pass-through operand).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/// Stage 1 for distinct columns c0 … c0 + N − 1, 16 elements at a time (the last
/// elements of a line under a mask: the same operations on fewer lanes). With the
/// folded line count known at compile time (L > 0: kernels up to 7 high when folded,
/// 4 when not), the weights stay in registers across the line.
template <int N, int L>
__attribute__((target("avx512f"))) void columns_avx512(const float* const* rows, const FullSum& f,
                                                       int c0, int count, float* cols,
                                                       std::size_t stride) {
  const int lines = L > 0 ? L : f.lines, height = f.height, columns = f.columns;
  const bool fold = f.fold;
  const float* const weights = f.weights.data() + c0;
  __m512 held[L > 0 ? L : 1][N];
  if constexpr (L > 0)
    for (int j = 0; j < L; ++j)
      for (int c = 0; c < N; ++c)
        held[j][c] = _mm512_set1_ps(weights[static_cast<std::size_t>(j * columns + c)]);
  for (int m = 0; m < count; m += 16) {
    const auto lanes = static_cast<__mmask16>(count - m >= 16 ? 0xFFFF : (1u << (count - m)) - 1u);
    __m512 a[N];
#pragma GCC unroll 8
    for (int c = 0; c < N; ++c) a[c] = _mm512_setzero_ps();
#pragma GCC unroll 4
    for (int j = 0; j < lines; ++j) {
      __m512 p = _mm512_maskz_loadu_ps(lanes, rows[j] + m);
      if (fold && j != height - 1 - j)
        p = _mm512_add_ps(p, _mm512_maskz_loadu_ps(lanes, rows[height - 1 - j] + m));
      if constexpr (L > 0) {
#pragma GCC unroll 8
        for (int c = 0; c < N; ++c) a[c] = _mm512_fmadd_ps(held[j][c], p, a[c]);
      } else {
        const float* w = weights + static_cast<std::size_t>(j * columns);
#pragma GCC unroll 8
        for (int c = 0; c < N; ++c) a[c] = _mm512_fmadd_ps(_mm512_set1_ps(w[c]), p, a[c]);
      }
    }
#pragma GCC unroll 8
    for (int c = 0; c < N; ++c)
      _mm512_mask_storeu_ps(cols + static_cast<std::size_t>(c0 + c) * stride + m, lanes, a[c]);
  }
}

template <int N>
__attribute__((target("avx512f"))) void columns_avx512(const float* const* rows, const FullSum& f,
                                                       int c0, int count, float* cols,
                                                       std::size_t stride) {
  switch (N <= 4 ? f.lines : 0) {
    case 1:
      return columns_avx512<N, 1>(rows, f, c0, count, cols, stride);
    case 2:
      return columns_avx512<N, 2>(rows, f, c0, count, cols, stride);
    case 3:
      return columns_avx512<N, 3>(rows, f, c0, count, cols, stride);
    case 4:
      return columns_avx512<N, 4>(rows, f, c0, count, cols, stride);
    default:
      return columns_avx512<N, 0>(rows, f, c0, count, cols, stride);
  }
}

__attribute__((target("avx512f"))) void direct_line_avx512(const float* const* rows,
                                                           const FullSum& f, int width, float* cols,
                                                           std::size_t stride, float* out) {
  static constexpr ColumnGroups groups = {
      &columns_avx512<1>, &columns_avx512<2>, &columns_avx512<3>, &columns_avx512<4>,
      &columns_avx512<5>, &columns_avx512<6>, &columns_avx512<7>, &columns_avx512<8>};
  all_columns(groups, rows, f, width, cols, stride);
  const auto tap = column_taps(cols, stride, f);
  const int taps = f.width;
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    __m512 acc = _mm512_loadu_ps(tap[0] + x);
    for (int i = 1; i < taps; ++i)
      acc = _mm512_add_ps(acc, _mm512_loadu_ps(tap[static_cast<std::size_t>(i)] + x));
    _mm512_storeu_ps(out + x, acc);
  }
  sum_columns_portable(cols, stride, f, x, width, out);
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/// Stage 1 with AVX2 and FMA, 8 elements at a time (the last under a mask).
template <int N>
__attribute__((target("avx2,fma"))) void columns_avx2(const float* const* rows, const FullSum& f,
                                                      int c0, int count, float* cols,
                                                      std::size_t stride) {
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const int lines = f.lines, height = f.height, columns = f.columns;
  const bool fold = f.fold;
  const float* const weights = f.weights.data() + c0;
  for (int m = 0; m < count; m += 8) {
    const __m256i lanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(count - m), lane);
    __m256 a[N];
#pragma GCC unroll 8
    for (int c = 0; c < N; ++c) a[c] = _mm256_setzero_ps();
    for (int j = 0; j < lines; ++j) {
      __m256 p = _mm256_maskload_ps(rows[j] + m, lanes);
      if (fold && j != height - 1 - j)
        p = _mm256_add_ps(p, _mm256_maskload_ps(rows[height - 1 - j] + m, lanes));
      const float* w = weights + static_cast<std::size_t>(j * columns);
#pragma GCC unroll 8
      for (int c = 0; c < N; ++c) a[c] = _mm256_fmadd_ps(_mm256_set1_ps(w[c]), p, a[c]);
    }
#pragma GCC unroll 8
    for (int c = 0; c < N; ++c)
      _mm256_maskstore_ps(cols + static_cast<std::size_t>(c0 + c) * stride + m, lanes, a[c]);
  }
}

__attribute__((target("avx2,fma"))) void direct_line_avx2(const float* const* rows,
                                                          const FullSum& f, int width, float* cols,
                                                          std::size_t stride, float* out) {
  static constexpr ColumnGroups groups = {&columns_avx2<1>, &columns_avx2<2>, &columns_avx2<3>,
                                          &columns_avx2<4>, &columns_avx2<5>, &columns_avx2<6>,
                                          &columns_avx2<7>, &columns_avx2<8>};
  all_columns(groups, rows, f, width, cols, stride);
  const auto tap = column_taps(cols, stride, f);
  const int taps = f.width;
  int x = 0;
  for (; x + 8 <= width; x += 8) {
    __m256 acc = _mm256_loadu_ps(tap[0] + x);
    for (int i = 1; i < taps; ++i)
      acc = _mm256_add_ps(acc, _mm256_loadu_ps(tap[static_cast<std::size_t>(i)] + x));
    _mm256_storeu_ps(out + x, acc);
  }
  sum_columns_portable(cols, stride, f, x, width, out);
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
  const double ratio = std::ceil(size_arcmin / element_arcmin - 1e-9);
  // Clamped before the conversion: a ratio beyond int's range (1e12′ over 0.1′) is
  // undefined behaviour as an int and came out as 1. Anything that large is only ever
  // compared against max_kernel_side, so any value above it serves.
  constexpr double cap = 1 << 30;
  const int n = !(ratio <= cap) ? static_cast<int>(cap) + 1 : std::max(1, static_cast<int>(ratio));
  return n % 2 == 1 ? n : n + 1;
}

std::optional<KernelProblem> kernel_problem(const TransferFunction& t, ElementSize e) {
  const std::string sides = "from 1 to " + std::to_string(max_kernel_side);
  switch (t.kind) {
    case KernelKind::weights: {
      if (!odd_side(t.width)) return KernelProblem{"width", "kernel width must be odd, " + sides};
      if (!odd_side(t.height))
        return KernelProblem{"height", "kernel height must be odd, " + sides};
      if (t.weights.size() != static_cast<std::size_t>(t.width * t.height))
        return KernelProblem{"weights", "has " + std::to_string(t.weights.size()) +
                                            " weights, expected width × height = " +
                                            std::to_string(t.width * t.height)};
      for (double w : t.weights)
        if (!std::isfinite(w)) return KernelProblem{"weights", "the weights must be finite"};
      if (!(std::accumulate(t.weights.begin(), t.weights.end(), 0.0) > 0.0))
        return KernelProblem{"weights",
                             "the weights must have a positive sum (they are normalized by it)"};
      return std::nullopt;
    }
    case KernelKind::uniform:
      if (!odd_side(t.width) || !odd_side(t.height))
        return KernelProblem{"uniform", "width and height must be odd, " + sides};
      return std::nullopt;
    case KernelKind::gaussian: {
      if (!(t.gaussian_width_arcmin > 0.0) || !(t.gaussian_height_arcmin > 0.0) ||
          !std::isfinite(t.gaussian_width_arcmin) || !std::isfinite(t.gaussian_height_arcmin))
        return KernelProblem{"gaussian",
                             "a Gaussian's size of significant return must be positive arcminutes"};
      if (e.horizontal_arcmin > 0.0 && e.vertical_arcmin > 0.0 &&
          (gaussian_support(t.gaussian_width_arcmin, e.horizontal_arcmin) > max_kernel_side ||
           gaussian_support(t.gaussian_height_arcmin, e.vertical_arcmin) > max_kernel_side))
        return KernelProblem{"gaussian", "the Gaussian covers more than " +
                                             std::to_string(max_kernel_side) +
                                             " elements at this field of view and resolution"};
      return std::nullopt;
    }
  }
  return KernelProblem{"", "unknown kernel kind"};
}

std::string validate(const TransferFunction& t, ElementSize e) {
  const std::optional<KernelProblem> problem = kernel_problem(t, e);
  return problem ? problem->message : std::string();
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

FullSum full_sum(const Kernel& k) {
  FullSum f;
  f.width = k.width;
  f.height = k.height;
  auto w = [&](int i, int j) { return k.weights[static_cast<std::size_t>(j * k.width + i)]; };
  f.fold = true;
  for (int j = 0; j < k.height && f.fold; ++j)
    for (int i = 0; i < k.width; ++i)
      if (w(i, j) != w(i, k.height - 1 - j)) f.fold = false;
  bool mirror = true;
  for (int j = 0; j < k.height && mirror; ++j)
    for (int i = 0; i < k.width; ++i)
      if (w(i, j) != w(k.width - 1 - i, j)) mirror = false;
  f.lines = f.fold ? k.height / 2 + 1 : k.height;
  f.columns = mirror ? k.width / 2 + 1 : k.width;
  for (int i = 0; i < k.width; ++i)
    f.column_of.push_back(mirror ? std::min(i, k.width - 1 - i) : i);
  for (int j = 0; j < f.lines; ++j)
    for (int c = 0; c < f.columns; ++c) f.weights.push_back(w(c, j));
  return f;
}

LineConvolver::LineConvolver(const ToneImage& in, const Kernel& k, bool allow_separable)
    : in_(in),
      k_(k),
      separable_(allow_separable && k.separable()),
      full_(separable_ ? FullSum{} : full_sum(k)),
      padded_width_(in.width + 2 * (k.width / 2)),
      ring_(separable_
                ? static_cast<std::size_t>(k.height) * static_cast<std::size_t>(padded_width_)
                : 0),
      held_(static_cast<std::size_t>(k.height), std::numeric_limits<int>::min()),
      rows_(static_cast<std::size_t>(k.height)),
      column_sums_(separable_ ? static_cast<std::size_t>(padded_width_)
                              : static_cast<std::size_t>(full_.columns) * column_stride()) {}

void LineConvolver::line(int y, float* out) {
  const int rx = k_.width / 2, ry = k_.height / 2;
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!separable_) {
    // The full sum reads the image's lines in place; it extends them at the ends itself.
    for (int j = 0; j < k_.height; ++j)
      rows_[static_cast<std::size_t>(j)] = in_.row(std::clamp(y - ry + j, 0, in_.height - 1));
    const std::size_t stride = column_stride();
    if (avx512)
      direct_line_avx512(rows_.data(), full_, in_.width, column_sums_.data(), stride, out);
    else if (avx2)
      direct_line_avx2(rows_.data(), full_, in_.width, column_sums_.data(), stride, out);
    else
      direct_line(rows_.data(), full_, in_.width, column_sums_.data(), stride, out);
    return;
  }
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
  separable_line(rows_.data(), k_, in_.width, column_sums_.data(), out);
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
