#include "sensor/noise.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <vector>

#include "core/random.hpp"

namespace aeoss {

namespace {

// Gaussian values come from the element's 32 bits b through the inverse distribution,
// evaluated by octaves of the smaller tail probability: q = min(p, 1 − p) with
// p = (b + ½) / 2³², and q = m · 2⁻ᵉ, 1 ≤ m < 2, for e = 2 … 33 (32 octaves). In each
// octave Φ⁻¹(q) is a cubic in s = m − 1.5, interpolated at the four Chebyshev nodes
// (largest error 2.3·10⁻⁴ σ, in the octave next to the median; the tails reach
// ±6.3 σ). With t = b or its complement, whichever is below 2³¹, q = (2t + 1) / 2³³:
// the float of the odd integer 2t + 1 carries q's mantissa m, and its exponent E
// (127 … 158) names the octave, so the evaluation is integer operations, one
// conversion, a 32-entry lookup of four coefficients by E mod 32 (one register-pair
// permute each with AVX-512) and three fused multiply-adds: no table in memory, no
// gathers, no branch for the tails. The sign is p's side of ½.
constexpr int octaves = 32;

struct OctaveCubics {
  // Φ⁻¹(q) = ((c3 · s + c2) · s + c1) · s + c0 for q in [2^-(k+2), 2^-(k+1)), the octave
  // k = 158 − E, stored at E mod 32.
  alignas(64) std::array<float, octaves> c0{}, c1{}, c2{}, c3{};
  OctaveCubics() {
    constexpr double pi = 3.141592653589793;
    for (int k = 0; k < octaves; ++k) {
      const double scale = std::ldexp(1.0, -(k + 2));
      // Newton's divided differences at the Chebyshev nodes of s in [−½, ½] …
      std::array<double, 4> node{}, d{};
      for (std::size_t n = 0; n < 4; ++n) {
        node[n] = 0.5 * std::cos(pi * (static_cast<double>(n) + 0.5) / 4.0);
        d[n] = normal_quantile((1.5 + node[n]) * scale);
      }
      for (std::size_t level = 1; level < 4; ++level)
        for (std::size_t n = 3; n >= level; --n)
          d[n] = (d[n] - d[n - 1]) / (node[n] - node[n - level]);
      // … expanded into powers of s (a[i] is the coefficient of sⁱ), innermost first:
      // d0 + (s − x0)(d1 + (s − x1)(d2 + (s − x2) d3)).
      std::array<double, 4> a{d[3], 0.0, 0.0, 0.0};
      for (int n = 2; n >= 0; --n) {
        const double x = node[static_cast<std::size_t>(n)];
        for (std::size_t i = 3; i >= 1; --i) a[i] = a[i - 1] - x * a[i];
        a[0] = -x * a[0] + d[static_cast<std::size_t>(n)];
      }
      const auto i = static_cast<std::size_t>((158 - k) & 31);
      c0[i] = static_cast<float>(a[0]);
      c1[i] = static_cast<float>(a[1]);
      c2[i] = static_cast<float>(a[2]);
      c3[i] = static_cast<float>(a[3]);
    }
  }
};

const OctaveCubics& cubics() {
  static const OctaveCubics t;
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

constexpr std::uint32_t element_bits(std::uint32_t k0, std::uint32_t k1, std::uint32_t index) {
  return lowbias32(lowbias32(index + k0) ^ k1);
}

constexpr float uniform_value(std::uint32_t bits) {
  const float u = (static_cast<float>(static_cast<std::int32_t>(bits >> 8)) + 0.5f) * 0x1.0p-24f;
  return (2.0f * u - 1.0f) * 1.7320508f;  // ±√3: unit variance
}

// The largest float below 2³²: 2t + 1 rounds up to 2³² (q = ½) only for the two middle
// values of b, which are kept in the octave below ½.
constexpr float below_2_32 = 4294967040.0f;

/// The Gaussian value of one element's bits; the vector paths compute exactly this.
float gaussian_value(std::uint32_t bits, const OctaveCubics& t) {
  const bool upper = bits >> 31;
  const std::uint32_t tail = upper ? ~bits : bits;  // below 2³¹: q = (2 · tail + 1) / 2³³
  const float odd = std::min(static_cast<float>(2u * tail + 1u), below_2_32);
  const auto qb = std::bit_cast<std::uint32_t>(odd);
  const auto k = static_cast<std::size_t>((qb >> 23) & 31u);  // the octave's place
  const float s = std::bit_cast<float>((qb & 0x7FFFFFu) | 0x3F800000u) - 1.5f;
  const float y = std::fma(std::fma(std::fma(t.c3[k], s, t.c2[k]), s, t.c1[k]), s, t.c0[k]);
  return upper ? -y : y;
}

// GCC 12 warns inside its own AVX-512 intrinsics (their undefined pass-through operand).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

__attribute__((target("avx512f"))) inline __m512i lowbias32_avx512(__m512i x) {
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(0x7feb352d));
  x = _mm512_xor_si512(x, _mm512_srli_epi32(x, 15));
  x = _mm512_mullo_epi32(x, _mm512_set1_epi32(static_cast<int>(0x846ca68bu)));
  return _mm512_xor_si512(x, _mm512_srli_epi32(x, 16));
}

/// Values for a line, 16 elements at a time with AVX-512: the same integer hash and the
/// same float operations as `uniform_value` and `gaussian_value`.
__attribute__((target("avx512f"))) int noise_line_avx512(std::uint32_t k0, std::uint32_t k1,
                                                         std::uint32_t first, int count,
                                                         NoiseShape shape, const OctaveCubics& t,
                                                         float* out) {
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i key0 = _mm512_set1_epi32(static_cast<int>(k0)),
                key1 = _mm512_set1_epi32(static_cast<int>(k1));
  // The coefficients of all 32 octaves, two registers each.
  const __m512 c0a = _mm512_load_ps(t.c0.data()), c0b = _mm512_load_ps(t.c0.data() + 16);
  const __m512 c1a = _mm512_load_ps(t.c1.data()), c1b = _mm512_load_ps(t.c1.data() + 16);
  const __m512 c2a = _mm512_load_ps(t.c2.data()), c2b = _mm512_load_ps(t.c2.data() + 16);
  const __m512 c3a = _mm512_load_ps(t.c3.data()), c3b = _mm512_load_ps(t.c3.data() + 16);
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
    const __mmask16 upper = _mm512_cmplt_epi32_mask(b, _mm512_setzero_si512());  // b ≥ 2³¹
    const __m512i tail = _mm512_mask_xor_epi32(b, upper, b, _mm512_set1_epi32(-1));
    const __m512 odd = _mm512_min_ps(
        _mm512_cvtepu32_ps(_mm512_add_epi32(_mm512_add_epi32(tail, tail), _mm512_set1_epi32(1))),
        _mm512_set1_ps(below_2_32));
    const __m512i qb = _mm512_castps_si512(odd);
    const __m512i k = _mm512_srli_epi32(qb, 23);  // the permutes read its low five bits
    const __m512 s = _mm512_sub_ps(
        _mm512_castsi512_ps(_mm512_or_si512(_mm512_and_si512(qb, _mm512_set1_epi32(0x7FFFFF)),
                                            _mm512_set1_epi32(0x3F800000))),
        _mm512_set1_ps(1.5f));
    __m512 y = _mm512_permutex2var_ps(c3a, k, c3b);
    y = _mm512_fmadd_ps(y, s, _mm512_permutex2var_ps(c2a, k, c2b));
    y = _mm512_fmadd_ps(y, s, _mm512_permutex2var_ps(c1a, k, c1b));
    y = _mm512_fmadd_ps(y, s, _mm512_permutex2var_ps(c0a, k, c0b));
    const __m512i sign = _mm512_set1_epi32(static_cast<int>(0x80000000u));
    _mm512_storeu_ps(out + x, _mm512_castsi512_ps(_mm512_mask_xor_epi32(
                                  _mm512_castps_si512(y), upper, _mm512_castps_si512(y), sign)));
  }
  return x;  // the elements done; the caller finishes the rest
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif

__attribute__((target("avx2"))) inline __m256i lowbias32_avx2(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(0x7feb352d));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x846ca68bu)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

/// The same with AVX2 and FMA, 8 elements at a time; the coefficients are gathered.
/// AVX2 has no unsigned conversion: the two 16-bit halves convert exactly and their
/// sum rounds once, as the single conversion does.
__attribute__((target("avx2,fma"))) int noise_line_avx2(std::uint32_t k0, std::uint32_t k1,
                                                        std::uint32_t first, int count,
                                                        NoiseShape shape, const OctaveCubics& t,
                                                        float* out) {
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i key0 = _mm256_set1_epi32(static_cast<int>(k0)),
                key1 = _mm256_set1_epi32(static_cast<int>(k1));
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
    const __m256i upper = _mm256_srai_epi32(b, 31);  // all ones where b ≥ 2³¹
    const __m256i tail = _mm256_xor_si256(b, upper);
    const __m256i odd = _mm256_add_epi32(_mm256_add_epi32(tail, tail), _mm256_set1_epi32(1));
    const __m256 whole = _mm256_add_ps(
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(odd, 16)), _mm256_set1_ps(65536.0f)),
        _mm256_cvtepi32_ps(_mm256_and_si256(odd, _mm256_set1_epi32(0xFFFF))));
    const __m256i qb = _mm256_castps_si256(_mm256_min_ps(whole, _mm256_set1_ps(below_2_32)));
    const __m256i k = _mm256_and_si256(_mm256_srli_epi32(qb, 23), _mm256_set1_epi32(31));
    const __m256 s = _mm256_sub_ps(
        _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(qb, _mm256_set1_epi32(0x7FFFFF)),
                                            _mm256_set1_epi32(0x3F800000))),
        _mm256_set1_ps(1.5f));
    __m256 y = _mm256_i32gather_ps(t.c3.data(), k, 4);
    y = _mm256_fmadd_ps(y, s, _mm256_i32gather_ps(t.c2.data(), k, 4));
    y = _mm256_fmadd_ps(y, s, _mm256_i32gather_ps(t.c1.data(), k, 4));
    y = _mm256_fmadd_ps(y, s, _mm256_i32gather_ps(t.c0.data(), k, 4));
    const __m256i sign = _mm256_and_si256(upper, _mm256_set1_epi32(static_cast<int>(0x80000000u)));
    _mm256_storeu_ps(out + x, _mm256_castsi256_ps(_mm256_xor_si256(_mm256_castps_si256(y), sign)));
  }
  return x;  // the elements done; the caller finishes the rest
}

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
  return element_bits(static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32),
                      static_cast<std::uint32_t>(index));
}

float gaussian_noise_value(std::uint32_t bits) { return gaussian_value(bits, cubics()); }

void unit_noise(std::uint64_t seed, int frame, std::uint64_t first, int count, NoiseShape shape,
                float* out) {
  const std::uint64_t key = frame_key(seed, frame);
  const auto k0 = static_cast<std::uint32_t>(key), k1 = static_cast<std::uint32_t>(key >> 32);
  const OctaveCubics& t = cubics();
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  int x = 0;
  if (avx512)
    x = noise_line_avx512(k0, k1, static_cast<std::uint32_t>(first), count, shape, t, out);
  if (avx2)
    x += noise_line_avx2(k0, k1, static_cast<std::uint32_t>(first) + static_cast<std::uint32_t>(x),
                         count - x, shape, t, out + x);
  for (; x < count; ++x) {
    const std::uint32_t bits =
        element_bits(k0, k1, static_cast<std::uint32_t>(first) + static_cast<std::uint32_t>(x));
    out[x] = shape == NoiseShape::uniform ? uniform_value(bits) : gaussian_value(bits, t);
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
