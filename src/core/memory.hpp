#pragma once
/// Keeps freed frame-sized buffers in the process instead of returning them to the
/// system, so that the next frame's images do not page-fault afresh (glibc's malloc
/// otherwise maps and unmaps every multi-megabyte image). Call once at start-up.
namespace aeoss {
void keep_freed_frame_buffers();
}
