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
/// function of (seed, frame, i), so it does not depend on threads or frame order.
/// One SplitMix64 output (keyed by seed and frame, counted by element pair) gives two
/// 32-bit uniforms, one per element of the pair. Gaussian values come from the
/// inverse normal distribution: a 4096-interval table with linear interpolation in
/// the centre (error below 10⁻³ σ), the exact quantile in the outer 8 intervals on
/// each side (beyond ±2.9 σ), so the tails are not cut off short of ±6.2 σ.
#include <cstdint>

#include "core/frame_spec.hpp"
#include "core/image.hpp"

namespace aeoss {

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1 (Acklam's rational approximation
/// refined by one Halley step on erfc: about 1e-15 relative).
double normal_quantile(double p);

/// A zero-mean, unit-variance value of the shape from 32 uniform bits.
float unit_noise(std::uint32_t bits, NoiseShape shape);

/// The two 32-bit uniforms of elements 2·pair and 2·pair + 1 of a frame.
std::uint64_t noise_bits(std::uint64_t seed, int frame, std::uint64_t pair);

void add_noise(ToneImage& image, double noise_percent, NoiseModel model, NoiseShape shape,
               std::uint64_t seed, int frame);

}  // namespace aeoss
