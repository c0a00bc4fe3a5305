#pragma once
/// A dense row-major image of one channel. Pixel (0,0) is the top-left; row y holds
/// scan line y. Images are plain values: copyable, comparable, no hidden state.
#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace aeoss {

/// std::allocator, except that a vector's new elements without a given value are
/// default-initialized: for numbers, left unset rather than zeroed.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Asks for an image whose pixels are left unset, for a stage that writes every one.
struct Unset {};
inline constexpr Unset unset{};

template <class T>
struct Image {
  int width = 0;
  int height = 0;
  std::vector<T, DefaultInitAllocator<T>> pixels;

  Image() = default;
  Image(int w, int h, T fill = T{})
      : width(w),
        height(h),
        pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}
  Image(int w, int h, Unset)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {}

  [[nodiscard]] std::size_t index(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  T& at(int x, int y) { return pixels[index(x, y)]; }
  const T& at(int x, int y) const { return pixels[index(x, y)]; }
  T* row(int y) { return pixels.data() + index(0, y); }
  const T* row(int y) const { return pixels.data() + index(0, y); }
  [[nodiscard]] std::size_t size() const { return pixels.size(); }
  bool operator==(const Image&) const = default;
};

using ToneImage = Image<float>;       ///< tones on the 0–255 scale, float until quantization
using DepthImage = Image<float>;      ///< distance from the sensor, metres (infinity: nothing hit)
using FaceIdImage = Image<unsigned>;  ///< face index, or `no_face`

inline constexpr unsigned no_face = 0xFFFFFFFFu;

}  // namespace aeoss
