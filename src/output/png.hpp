#pragma once
/// PNG encoding in memory with libspng: grey, 8 or 16 bits, the description as a `tEXt`
/// chunk with the keyword `Description` (OpenImageIO reads it as `ImageDescription`).
/// The bytes are a function of the pixels, the description and the settings alone.
///
/// The default settings were chosen by measurement on the fly-in's noisy FLIR frames
/// (`bench/png_bench.cpp`, docs/output.md): zlib level 1 with the filter chosen per row
/// from all five encodes about 10× faster than OpenImageIO's default (level 6) for a
/// file a few per cent larger.
#include <cstdint>
#include <string>
#include <vector>

namespace aeoss {

struct PngSettings {
  int level = 1;           ///< zlib level, 0 (store) to 9
  bool all_filters = true; ///< per-row choice among the five filters; false: none
};

/// `pixels`: width × height samples, rows top to bottom; 16-bit samples in host order.
/// Throws `std::runtime_error` naming libspng's reason when encoding fails.
std::vector<unsigned char> encode_png(const std::uint8_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});
std::vector<unsigned char> encode_png(const std::uint16_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings = {});

}  // namespace aeoss
