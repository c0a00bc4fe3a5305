#pragma once
/// A dense row-major image of one channel. Pixel (0,0) is the top-left; row y holds
/// scan line y. Images are plain values: copyable, comparable, no hidden state.
#include <cassert>
#include <cstddef>
#include <vector>

namespace aeoss {

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T> pixels;

  Image() = default;
  Image(int w, int h, T fill = T{})
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}

  [[nodiscard]] std::size_t index(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
  T& at(int x, int y) { return pixels[index(x, y)]; }
  const T& at(int x, int y) const { return pixels[index(x, y)]; }
  T* row(int y) { return pixels.data() + index(0, y); }
  const T* row(int y) const { return pixels.data() + index(0, y); }
  [[nodiscard]] std::size_t size() const { return pixels.size(); }
  bool operator==(const Image&) const = default;
};

using ToneImage = Image<float>;        ///< tones on the 0–255 scale, float until quantization
using DepthImage = Image<float>;       ///< distance from the sensor, metres (infinity: nothing hit)
using FaceIdImage = Image<unsigned>;   ///< face index, or `no_face`

inline constexpr unsigned no_face = 0xFFFFFFFFu;

}  // namespace aeoss
