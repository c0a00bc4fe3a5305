#include "analysis/oiio_convolve.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace aeoss {

ToneImage oiio_convolve(const ToneImage& in, const Kernel& kernel, int threads) {
  namespace OIIO = OIIO_NAMESPACE;
  const int rx = kernel.width / 2, ry = kernel.height / 2;
  // convolve reads outside the image as black, so the border is replicated into a
  // margin of the kernel's half size first and cropped away afterwards.
  const int pw = in.width + 2 * rx, ph = in.height + 2 * ry;
  std::vector<float> margin(static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph));
  for (int y = 0; y < ph; ++y) {
    const float* src = in.row(std::clamp(y - ry, 0, in.height - 1));
    float* dst = margin.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(pw);
    for (int x = 0; x < pw; ++x) dst[x] = src[std::clamp(x - rx, 0, in.width - 1)];
  }
  const OIIO::ImageBuf padded(OIIO::ImageSpec(pw, ph, 1, OIIO::TypeDesc::FLOAT), margin.data());
  OIIO::ImageSpec kspec(kernel.width, kernel.height, 1, OIIO::TypeDesc::FLOAT);
  kspec.x = -rx;
  kspec.y = -ry;
  OIIO::ImageBuf k(kspec, const_cast<float*>(kernel.weights.data()));
  OIIO::ImageBuf out;
  const OIIO::ROI roi(rx, rx + in.width, ry, ry + in.height, 0, 1, 0, 1);
  if (!OIIO::ImageBufAlgo::convolve(out, padded, k, false, roi, threads))
    throw std::runtime_error("OpenImageIO convolve: " + out.geterror());
  ToneImage result(in.width, in.height);
  out.get_pixels(roi, OIIO::TypeDesc::FLOAT, result.pixels.data());
  return result;
}

}  // namespace aeoss
