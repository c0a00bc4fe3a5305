#include "core/memory.hpp"

#include <malloc.h>

namespace aeoss {

void keep_freed_frame_buffers() {
  // Images up to 512 MiB come from the heap, and freed memory stays mapped.
  mallopt(M_MMAP_THRESHOLD, 512 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
}

}  // namespace aeoss
