#pragma once
/// Writing a file atomically: the bytes go to a temporary file beside the final name
/// (same folder, so the rename cannot cross file systems), every write and the close
/// are checked, and only a completely written temporary file is renamed onto the final
/// name. On any failure — a short or failed write (disk full, quota), a failed close
/// (a network file system reports there), a failed rename — the temporary file is
/// removed and an `OutputError` names the final path and the reason; whatever was at
/// the final name before is untouched.
///
/// Temporary names are `.<stem>.<pid>-<n>.tmp<extension>`: hidden (a leading dot) so
/// that a folder listing or `ffmpeg -i frame_%04d.png` never picks one up, and unique
/// to the process and call. `remove_stale_temporaries` removes those a killed run left.
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace aeoss {

/// The system calls every output file goes through. Tests replace them to inject
/// faults (ENOSPC after so many bytes, EIO at close) without a full disk.
struct FileCalls {
  int (*open)(const char* path, int flags, mode_t mode);
  ssize_t (*write)(int fd, const void* data, std::size_t size);
  int (*close)(int fd);
};
/// The calls in use (the real ones unless a test replaced them).
const FileCalls& file_calls();
/// Replaces the calls (`nullptr`: the real ones again). For tests; not thread-safe.
void set_file_calls(const FileCalls* calls);

/// Large files (`streamed_file_bytes` or more) are streamed to the disk: their write-back
/// starts as they are closed, and once 8 more such files have been written, the
/// cached pages of the first are dropped (they are clean by then; pages still being
/// written are left to the kernel). New page-cache pages cost far more to fill than
/// pages the cache has just given back: writing a 3.7 MB file into a new name took 3.77 ms
/// of CPU on the 2-core VM this was measured on, against 0.87 ms when each file replaced
/// the last and 0.71 ms streamed (bench/page_cache_write.py, docs/ground-truth.md). Nothing written
/// changes.
constexpr std::size_t streamed_file_bytes = std::size_t{1} << 20;

/// A file being written: buffered, every write and the close checked. A failure
/// throws `std::runtime_error` with the system's reason (`No space left on device`).
class CheckedFile {
 public:
  explicit CheckedFile(const std::filesystem::path& file);
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;
  /// Closes the file if `close` was not called (errors ignored: the file is abandoned).
  ~CheckedFile();
  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// Writes what is buffered and closes; throws when either fails.
  void close();
  /// Whether the file is large enough to be streamed (buffered bytes included).
  [[nodiscard]] bool streamed() const { return written_ + buffer_.size() >= streamed_file_bytes; }

 private:
  void flush();
  void write_through(const char* data, std::size_t size);
  int fd_ = -1;
  std::string buffer_;
  std::size_t written_ = 0;  ///< bytes written through to the file
};

/// Writes `file` atomically from what `fill` writes into the temporary file.
void write_atomically(const std::filesystem::path& file,
                      const std::function<void(CheckedFile& temporary)>& fill);
/// Writes `file` atomically with these bytes.
void write_bytes_atomically(const std::filesystem::path& file, const void* data, std::size_t size);

/// A fresh temporary name beside `file` in that pattern (`.<stem>.<pid>-<n>.tmp<ext>`).
std::filesystem::path temporary_beside(const std::filesystem::path& file);

/// True for a name this code gives temporary files (`.frame_0001.1234-5.tmp.png`).
bool is_temporary_name(std::string_view name);
/// Removes every temporary file of that pattern in `folder` whose process is not running
/// on this host (a run killed before it could clean up); returns how many it removed.
/// Not recursive. A failure to remove one is an `OutputError`.
std::size_t remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace aeoss
