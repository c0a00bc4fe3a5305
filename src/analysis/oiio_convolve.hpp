#pragma once
/// OpenImageIO's `ImageBufAlgo::convolve` on a tone image, as a peer of Frame 4's own
/// transfer function in the speed-against-accuracy study (its own library,
/// `aeoss_oiio_peer`, linked by the study alone). The kernel is handed over as given (already
/// normalized), the image edges are extended by repeating the border element as Frame 4 does, and
/// `threads` bounds OpenImageIO's own parallelism (1: one thread, like Frame 4 per frame).
#include "core/image.hpp"
#include "sensor/kernel.hpp"

namespace aeoss {

ToneImage oiio_convolve(const ToneImage& in, const Kernel& kernel, int threads = 1);

}  // namespace aeoss
