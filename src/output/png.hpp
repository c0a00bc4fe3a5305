#pragma once
/// PNG encoding in memory with libspng: grey, 8 or 16 bits, the description as a `tEXt`
/// chunk with the keyword `Description` (OpenImageIO reads it as `ImageDescription`).
/// The bytes are a function of the pixels, the description and the settings alone.
///
/// The default settings were chosen by measurement (`build/bench/batch_bench
/// --benchmark_filter=png_level`, docs/output.md) on the fly-in's first FLIR frame,
/// 640×480, noisy: zlib level 1 without row filters encodes in 9.2 ms of CPU for
/// 268 986 bytes; the five filters add 5 ms for 0.6 % less, level 6 or 9 nothing
/// more; level 0 (stored) takes 0.26 ms but 15 % more bytes.
#include <cstdint>
#include <string>
#include <vector>

namespace aeoss {

struct PngSettings {
  int level = 1;           ///< zlib level, 0 (store) to 9
  bool all_filters = false; ///< per-row choice among the five filters; false: none
};

/// `pixels`: width × height samples, rows top to bottom; 16-bit samples in host order.
/// Throws `std::runtime_error` naming libspng's reason when encoding fails.
std::vector<unsigned char> encode_png(const std::uint8_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});
std::vector<unsigned char> encode_png(const std::uint16_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});

}  // namespace aeoss
