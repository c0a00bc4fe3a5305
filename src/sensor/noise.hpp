#pragma once
/// Frame 4's noise, added after the transfer function (the seed: "to most closely
/// simulate the situation in actual systems").
///
/// `noise_percent` is the standard deviation as a percentage of full scale (255), for
/// both shapes: Gaussian, or uniform on ±√3·σ. Additive noise (FLIR) has that
/// deviation everywhere; signal-dependent noise (LLLTV, photon-limited) has
/// σ·√(signal / 255), the stated deviation at full white and none at black.
///
/// The generator is counter-based: the value at element i of a frame is a pure
/// function of (seed, frame, i), so it does not depend on threads or frame order. The
/// frame's 64-bit key comes from core/random.hpp's `random_bits(seed, frame, …)`; the
/// element's 32 bits are two rounds of a 32-bit integer hash (Wellons' "lowbias32")
/// keyed by the two halves of that key — cheap enough to vectorize (i counts up to
/// 2³², far beyond any frame). Gaussian values come from the inverse normal
/// distribution, a cubic per octave of the tail probability (see noise.cpp): within
/// 2.3·10⁻⁴ σ of the exact quantile everywhere, tails reaching ±6.3 σ. The AVX-512,
/// AVX2 and portable paths compute the same values.
#include <cstdint>

#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1 (Acklam's rational approximation
/// refined by one Halley step on erfc: about 1e-15 relative).
double normal_quantile(double p);

/// The 32 random bits of element `index` of a frame.
std::uint32_t noise_bits(std::uint64_t seed, int frame, std::uint64_t index);
/// The Gaussian value of an element's bits: Φ⁻¹((bits + ½) / 2³²) to 2.3·10⁻⁴.
float gaussian_noise_value(std::uint32_t bits);
/// Zero-mean, unit-variance values of the shape for elements first … first + count − 1.
void unit_noise(std::uint64_t seed, int frame, std::uint64_t first, int count, NoiseShape shape,
                float* out);

void add_noise(ToneImage& image, double noise_percent, NoiseModel model, NoiseShape shape,
               std::uint64_t seed, int frame);

}  // namespace aeoss
