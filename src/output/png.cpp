#include "output/png.hpp"

#include <spng.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace aeoss {

namespace {

struct ContextDeleter {
  void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};

void check(int error, const char* step) {
  if (error != 0)
    throw std::runtime_error(std::string("PNG encoding failed (") + step +
                             "): " + spng_strerror(error));
}

std::vector<unsigned char> encode(const void* samples, std::size_t bytes, int width, int height,
                                  int bit_depth, const std::string& description,
                                  PngSettings settings) {
  std::unique_ptr<spng_ctx, ContextDeleter> ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw std::runtime_error("PNG encoding failed: out of memory");
  check(spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1), "buffer");
  check(spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, settings.level), "level");
  check(spng_set_option(ctx.get(), SPNG_FILTER_CHOICE,
                        settings.all_filters ? SPNG_FILTER_CHOICE_ALL : SPNG_FILTER_CHOICE_NONE),
        "filter");
  if (settings.strategy >= 0)
    check(spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_STRATEGY, settings.strategy), "strategy");
  spng_ihdr ihdr{};
  ihdr.width = static_cast<std::uint32_t>(width);
  ihdr.height = static_cast<std::uint32_t>(height);
  ihdr.bit_depth = static_cast<std::uint8_t>(bit_depth);
  ihdr.color_type = SPNG_COLOR_TYPE_GRAYSCALE;
  check(spng_set_ihdr(ctx.get(), &ihdr), "header");
  spng_text text{};
  if (!description.empty()) {
    const std::string keyword = "Description";
    keyword.copy(text.keyword, keyword.size());
    text.type = SPNG_TEXT;
    text.length = description.size();
    text.text = const_cast<char*>(description.data());  // spng copies it, never writes
    check(spng_set_text(ctx.get(), &text, 1), "description");
  }
  check(spng_encode_image(ctx.get(), samples, bytes, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE), "image");
  std::size_t size = 0;
  int error = 0;
  void* png = spng_get_png_buffer(ctx.get(), &size, &error);
  check(error, "buffer");
  std::vector<unsigned char> out(static_cast<unsigned char*>(png),
                                 static_cast<unsigned char*>(png) + size);
  std::free(png);
  return out;
}

}  // namespace

std::vector<unsigned char> encode_png(const std::uint8_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return encode(pixels, n, width, height, 8, description, settings);
}

std::vector<unsigned char> encode_png(const std::uint16_t* pixels, int width, int height,
                                      const std::string& description, PngSettings settings) {
  // SPNG_FMT_PNG takes 16-bit samples in host order (libspng swaps them for the file).
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return encode(pixels, 2 * n, width, height, 16, description, settings);
}

}  // namespace aeoss
