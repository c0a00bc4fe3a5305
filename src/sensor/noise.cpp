#include "sensor/noise.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace aeoss {

namespace {

constexpr int intervals = 4096;

struct QuantileTable {
  std::array<float, intervals> start{};  // Φ⁻¹(k / 4096)
  std::array<float, intervals> step{};   // Φ⁻¹((k + 1) / 4096) − Φ⁻¹(k / 4096)
  alignas(64) std::array<float, 2 * intervals> pairs{};  // start and step side by side
  QuantileTable() {
    std::array<double, intervals + 1> q{};
    for (int k = 1; k < intervals; ++k)
      q[static_cast<std::size_t>(k)] = normal_quantile(static_cast<double>(k) / intervals);
    // The outermost intervals are replaced by the exact quantile; any finite value will do here.
    q[0] = q[1];
    q[intervals] = q[intervals - 1];
    for (std::size_t k = 0; k < intervals; ++k) {
      start[k] = static_cast<float>(q[k]);
      step[k] = static_cast<float>(q[k + 1] - q[k]);
      pairs[2 * k] = start[k];
      pairs[2 * k + 1] = step[k];
    }
  }
};

const QuantileTable& table() {
  static const QuantileTable t;
  return t;
}

constexpr std::uint32_t lowbias32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

std::uint64_t frame_key(std::uint64_t seed, int frame) {
  return random_bits(seed, static_cast<std::uint64_t>(frame), 0x6E6F697365ull /* "noise" */);
}

// Element-wise loops over one scan line, compiled for AVX2 as well as the baseline;
// the same operations in the same order either way, so the values are identical on
// every machine (no fused multiply-add: the build has -ffp-contract=off).
__attribute__((target_clones("avx2", "default"))) void line_bits(std::uint32_t k0, std::uint32_t k1,
                                                                 std::uint32_t first, int count,
                                                                 std::uint32_t* bits) {
  for (int x = 0; x < count; ++x)
    bits[x] = lowbias32(lowbias32(first + static_cast<std::uint32_t>(x) + k0) ^ k1);
}

void line_gaussian_scalar(const std::uint32_t* bits, int count, const float* start,
                          const float* step, float* out) {
  for (int x = 0; x < count; ++x) {
    const std::uint32_t k = bits[x] >> 20;
    const float f = static_cast<float>(static_cast<std::int32_t>(bits[x] & 0xFFFFFu)) * 0x1.0p-20f;
    out[x] = start[k] + f * step[k];
  }
}

__attribute__((target_clones("avx2", "default"))) void line_uniform(const std::uint32_t* bits,
                                                                    int count, float* out) {
  for (int x = 0; x < count; ++x) {
    const float u =
        (static_cast<float>(static_cast<std::int32_t>(bits[x] >> 8)) + 0.5f) * 0x1.0p-24f;
    out[x] = (2.0f * u - 1.0f) * 1.7320508f;  // ±√3: unit variance
  }
}

[[gnu::always_inline]] inline float exact_tail(std::uint32_t bits) {
  return static_cast<float>(normal_quantile((static_cast<double>(bits) + 0.5) * 0x1.0p-32));
}

__attribute__((target("avx2"))) inline __m256i lowbias32_avx2(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(0x7feb352d));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x846ca68bu)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

/// Bits, and values of either shape, for a line in one pass with AVX2: the same
/// integer hash and the same float operations as the scalar path, so the same values.
__attribute__((target("avx2"))) int noise_line_avx2(std::uint32_t k0, std::uint32_t k1,
                                                    std::uint32_t first, int count,
                                                    NoiseShape shape, const float* start,
                                                    const float* step, float* out) {
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i key0 = _mm256_set1_epi32(static_cast<int>(k0)),
                key1 = _mm256_set1_epi32(static_cast<int>(k1));
  const __m256i mask = _mm256_set1_epi32(0xFFFFF), last = _mm256_set1_epi32(intervals - 1);
  int x = 0;
  for (; x + 8 <= count; x += 8) {
    const __m256i index = _mm256_add_epi32(
        _mm256_set1_epi32(static_cast<int>(first + static_cast<std::uint32_t>(x))), lanes);
    const __m256i b =
        lowbias32_avx2(_mm256_xor_si256(lowbias32_avx2(_mm256_add_epi32(index, key0)), key1));
    if (shape == NoiseShape::uniform) {
      const __m256 u = _mm256_mul_ps(
          _mm256_add_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(b, 8)), _mm256_set1_ps(0.5f)),
          _mm256_set1_ps(0x1.0p-24f));
      _mm256_storeu_ps(out + x, _mm256_mul_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(2.0f), u),
                                                            _mm256_set1_ps(1.0f)),
                                              _mm256_set1_ps(1.7320508f)));
      continue;
    }
    const __m256i k = _mm256_srli_epi32(b, 20);
    const __m256 f =
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(b, mask)), _mm256_set1_ps(0x1.0p-20f));
    const __m256 s0 = _mm256_i32gather_ps(start, k, 4), d = _mm256_i32gather_ps(step, k, 4);
    _mm256_storeu_ps(out + x, _mm256_add_ps(s0, _mm256_mul_ps(f, d)));
    const __m256i tail =
        _mm256_or_si256(_mm256_cmpeq_epi32(k, _mm256_setzero_si256()), _mm256_cmpeq_epi32(k, last));
    if (const int m = _mm256_movemask_ps(_mm256_castsi256_ps(tail))) {
      alignas(32) std::uint32_t lane_bits[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(lane_bits), b);
      for (int l = 0; l < 8; ++l)
        if (m & (1 << l)) out[x + l] = exact_tail(lane_bits[l]);
    }
  }
  return x;  // the elements done; the caller finishes the rest
}

// GCC 12 warns inside its own AVX-512 intrinsics (their undefined pass-through operand).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f"))) inline __m512i lowbias32_avx512(__m512i x) {
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(0x7feb352d));
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 15));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(static_cast<int>(0x846ca68bu)));
  return _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
}

/// The same with AVX-512, 16 elements at a time.
__attribute__((target("avx512f"))) int noise_line_avx512(std::uint32_t k0, std::uint32_t k1,
                                                         std::uint32_t first, int count,
                                                         NoiseShape shape, const float* pairs,
                                                         float* out) {
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
  const __m512i key0 = _mm512_set1_epi32(static_cast<int>(k0)),
                key1 = _mm512_set1_epi32(static_cast<int>(k1));
  const __m512i mask = _mm512_set1_epi32(0xFFFFF), last = _mm512_set1_epi32(intervals - 1);
  int x = 0;
  for (; x + 16 <= count; x += 16) {
    const __m512i index = _mm512_add_epi32(
        _mm512_set1_epi32(static_cast<int>(first + static_cast<std::uint32_t>(x))), lanes);
    const __m512i b =
        lowbias32_avx512(_mm512_xor_si512(lowbias32_avx512(_mm512_add_epi32(index, key0)), key1));
    if (shape == NoiseShape::uniform) {
      const __m512 u = _mm512_mul_ps(
          _mm512_add_ps(_mm512_cvtepi32_ps(_mm512_srli_epi32(b, 8)), _mm512_set1_ps(0.5f)),
          _mm512_set1_ps(0x1.0p-24f));
      _mm512_storeu_ps(out + x, _mm512_mul_ps(_mm512_sub_ps(_mm512_mul_ps(_mm512_set1_ps(2.0f), u),
                                                            _mm512_set1_ps(1.0f)),
                                              _mm512_set1_ps(1.7320508f)));
      continue;
    }
    const __m512i k = _mm512_srli_epi32(b, 20);
    const __m512 f =
        _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_and_si512(b, mask)), _mm512_set1_ps(0x1.0p-20f));
    // One 64-bit gather per eight elements fetches both start and step.
    const __m512 lo = _mm512_castsi512_ps(
        _mm512_i32gather_epi64(_mm512_castsi512_si256(k), pairs, 8));
    const __m512 hi = _mm512_castsi512_ps(
        _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(k, 1), pairs, 8));
    const __m512 s0 = _mm512_permutex2var_ps(lo, even, hi), d = _mm512_permutex2var_ps(lo, odd, hi);
    _mm512_storeu_ps(out + x, _mm512_add_ps(s0, _mm512_mul_ps(f, d)));
    const __mmask16 tail = _mm512_cmpeq_epi32_mask(k, _mm512_setzero_si512()) |
                           _mm512_cmpeq_epi32_mask(k, last);
    if (tail) {
      alignas(64) std::uint32_t lane_bits[16];
      _mm512_store_si512(lane_bits, b);
      for (int l = 0; l < 16; ++l)
        if (tail & (1 << l)) out[x + l] = exact_tail(lane_bits[l]);
    }
  }
  return x;  // the elements done; the caller finishes the rest
}
#pragma GCC diagnostic pop

}  // namespace

double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double low = 0.02425;
  double x = 0.0;
  if (p < low || p > 1.0 - low) {
    const double q = std::sqrt(-2.0 * std::log(p < low ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - low) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step against the exact distribution.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * 3.141592653589793) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

std::uint32_t noise_bits(std::uint64_t seed, int frame, std::uint64_t index) {
  const std::uint64_t key = frame_key(seed, frame);
  return lowbias32(lowbias32(static_cast<std::uint32_t>(index) + static_cast<std::uint32_t>(key)) ^
                   static_cast<std::uint32_t>(key >> 32));
}

void unit_noise(std::uint64_t seed, int frame, std::uint64_t first, int count, NoiseShape shape,
                float* out) {
  const std::uint64_t key = frame_key(seed, frame);
  const auto k0 = static_cast<std::uint32_t>(key), k1 = static_cast<std::uint32_t>(key >> 32);
  const QuantileTable& t = table();
  static const bool avx2 = __builtin_cpu_supports("avx2");
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  int done = 0;
  if (avx512)
    done = noise_line_avx512(k0, k1, static_cast<std::uint32_t>(first), count, shape,
                             t.pairs.data(), out);
  if (avx2)
    done += noise_line_avx2(k0, k1, static_cast<std::uint32_t>(first + done), count - done, shape,
                            t.start.data(), t.step.data(), out + done);
  const int rest = count - done;
  if (rest == 0) return;
  thread_local std::vector<std::uint32_t> bits;
  bits.resize(static_cast<std::size_t>(rest));
  line_bits(k0, k1, static_cast<std::uint32_t>(first) + static_cast<std::uint32_t>(done), rest,
            bits.data());
  out += done;
  if (shape == NoiseShape::uniform) return line_uniform(bits.data(), rest, out);
  line_gaussian_scalar(bits.data(), rest, t.start.data(), t.step.data(), out);
  for (int x = 0; x < rest; ++x) {  // the outermost intervals, one element in 2048
    const std::uint32_t k = bits[static_cast<std::size_t>(x)] >> 20;
    if (k == 0 || k == intervals - 1) out[x] = exact_tail(bits[static_cast<std::size_t>(x)]);
  }
}

void add_noise(ToneImage& image, double noise_percent, NoiseModel model, NoiseShape shape,
               std::uint64_t seed, int frame) {
  if (noise_percent <= 0.0) return;
  const auto sigma = static_cast<float>(noise_percent / 100.0 * 255.0);
  std::vector<float> z(static_cast<std::size_t>(image.width));
  for (int y = 0; y < image.height; ++y) {
    unit_noise(seed, frame, image.index(0, y), image.width, shape, z.data());
    float* row = image.row(y);
    for (int x = 0; x < image.width; ++x) {
      if (model == NoiseModel::additive)
        row[x] += sigma * z[static_cast<std::size_t>(x)];
      else
        row[x] +=
            sigma * std::sqrt(std::max(row[x], 0.0f) / 255.0f) * z[static_cast<std::size_t>(x)];
    }
  }
}

}  // namespace aeoss
