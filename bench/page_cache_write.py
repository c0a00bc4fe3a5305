#!/usr/bin/env python3
"""CPU time to write one file of SIZE bytes (default 3 694 402, a 640x480 truth EXR) as
the atomic writer does (a temporary file, one write, close, rename), four ways, N files
each, in FOLDER (default: a new folder under /tmp, removed afterwards):

  new       every file a new name: the page cache takes new pages for it;
  replace   every file the same name: the replaced file's pages are given back first;
  streamed  new names, each file's write-back started at its close (sync_file_range)
            and the pages of the file written 8 files before dropped (posix_fadvise
            DONTNEED), as output/atomic_file.cpp does for files of 1 MiB or more;
  new       again, after the others (the cache now has pages given back).

Prints the median and lowest process CPU per file (ms) and the wall time of each way.
Usage: bench/page_cache_write.py [N] [SIZE] [FOLDER]"""
import ctypes
import os
import shutil
import sys
import tempfile
import time

n = int(sys.argv[1]) if len(sys.argv) > 1 else 60
size = int(sys.argv[2]) if len(sys.argv) > 2 else 3694402
folder = sys.argv[3] if len(sys.argv) > 3 else tempfile.mkdtemp(prefix="aeoss-page-cache-")
os.makedirs(folder, exist_ok=True)
libc = ctypes.CDLL("libc.so.6", use_errno=True)
libc.sync_file_range.argtypes = [ctypes.c_int, ctypes.c_longlong, ctypes.c_longlong, ctypes.c_uint]
SYNC_FILE_RANGE_WRITE = 2
data = os.urandom(size)


def way(name):
    times, kept = [], []
    wall = time.time()
    for i in range(n):
        final = os.path.join(folder, "same.exr" if name == "replace" else f"{name}-{i}.exr")
        t0 = time.process_time()
        fd = os.open(final + ".tmp", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.write(fd, data)
        if name == "streamed":
            libc.sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE)
        os.close(fd)
        os.rename(final + ".tmp", final)
        if name == "streamed":
            kept.append(final)
            if len(kept) > 8:
                old = os.open(kept.pop(0), os.O_RDONLY)
                os.posix_fadvise(old, 0, 0, os.POSIX_FADV_DONTNEED)
                os.close(old)
        times.append((time.process_time() - t0) * 1e3)
    times.sort()
    print(f"{name:9s} median {times[len(times) // 2]:6.2f} ms CPU a file, lowest {times[0]:6.2f}, "
          f"wall {time.time() - wall:5.2f} s for {n} files of {size} bytes")


try:
    for name in ["new", "replace", "streamed"]:
        way(name)
    way("new-again")
finally:
    shutil.rmtree(folder)
