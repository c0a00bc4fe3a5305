#include "output/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <system_error>

#include "core/error.hpp"

namespace aeoss {

namespace {

int real_open(const char* path, int flags, mode_t mode) { return ::open(path, flags, mode); }
ssize_t real_write(int fd, const void* data, std::size_t size) { return ::write(fd, data, size); }
int real_close(int fd) { return ::close(fd); }

constexpr FileCalls real_calls{real_open, real_write, real_close};
const FileCalls* calls = &real_calls;

constexpr std::string_view temporary_marker = ".tmp";

[[noreturn]] void fail_with_errno(const char* what) {
  throw std::runtime_error(fmt::format("{}: {}", what, std::strerror(errno)));
}

constexpr std::size_t buffer_size = 1 << 16;

/// The streamed files written last, oldest first; the oldest's pages are dropped when
/// more than `streamed_kept` are listed.
constexpr std::size_t streamed_kept = 8;
std::mutex streamed_mutex;
std::deque<std::filesystem::path> streamed;

void streamed_file_written(const std::filesystem::path& file) {
  std::filesystem::path oldest;
  {
    const std::lock_guard<std::mutex> lock(streamed_mutex);
    streamed.push_back(file);
    if (streamed.size() <= streamed_kept) return;
    oldest = std::move(streamed.front());
    streamed.pop_front();
  }
  // Advice only: a file gone or renamed over since is no matter.
  const int fd = ::open(oldest.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
  ::close(fd);
}

}  // namespace

std::filesystem::path temporary_beside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.parent_path() / fmt::format(".{}.{}-{}{}{}", file.stem().string(), getpid(),
                                          counter++, temporary_marker, file.extension().string());
}

const FileCalls& file_calls() { return *calls; }
void set_file_calls(const FileCalls* replacement) {
  calls = replacement ? replacement : &real_calls;
}

CheckedFile::CheckedFile(const std::filesystem::path& file) {
  // O_EXCL: a temporary name is never reused, so an existing file is somebody else's.
  fd_ = calls->open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) fail_with_errno("cannot create");
  buffer_.reserve(buffer_size);
}

CheckedFile::~CheckedFile() {
  if (fd_ >= 0) calls->close(fd_);
}

void CheckedFile::flush() {
  write_through(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void CheckedFile::write_through(const char* p, std::size_t left) {
  while (left > 0) {
    const ssize_t n = calls->write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_with_errno("write failed");
    // write() returning 0 for a non-zero size only happens when nothing more fits.
    if (n == 0) {
      errno = ENOSPC;
      fail_with_errno("write failed");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
    written_ += static_cast<std::size_t>(n);
  }
}

void CheckedFile::write(const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  if (buffer_.size() + size > buffer_size) flush();
  if (size >= buffer_size) {
    write_through(p, size);  // one large write straight from the caller's bytes, no copy
    return;
  }
  buffer_.append(p, size);
}

void CheckedFile::close() {
  flush();
  // A large file's write-back starts now (advice: an error here is the close's or
  // nobody's).
  if (streamed()) ::sync_file_range(fd_, 0, 0, SYNC_FILE_RANGE_WRITE);
  const int fd = fd_;
  fd_ = -1;
  if (calls->close(fd) != 0) fail_with_errno("close failed");
}

void write_atomically(const std::filesystem::path& file,
                      const std::function<void(CheckedFile&)>& fill) {
  const std::filesystem::path tmp = temporary_beside(file);
  std::string why;
  bool created = false, streamed_out = false;
  try {
    CheckedFile out(tmp);
    created = true;
    fill(out);
    streamed_out = out.streamed();
    out.close();
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::error_code ec;
  if (why.empty()) {
    std::filesystem::rename(tmp, file, ec);
    if (!ec) {
      if (streamed_out) streamed_file_written(file);
      return;
    }
    why = "cannot rename the temporary file: " + ec.message();
  }
  if (created) std::filesystem::remove(tmp, ec);
  throw OutputError(fmt::format("{}: cannot write: {}", file.string(), why));
}

void write_bytes_atomically(const std::filesystem::path& file, const void* data, std::size_t size) {
  write_atomically(file, [&](CheckedFile& out) { out.write(data, size); });
}

bool is_temporary_name(std::string_view name) {
  // .<stem>.<pid>-<n>.tmp<extension>
  if (name.size() < 2 || name[0] != '.') return false;
  const std::size_t marker = name.rfind(temporary_marker);
  if (marker == std::string_view::npos) return false;
  const std::string_view ext = name.substr(marker + temporary_marker.size());
  if (!ext.empty() && (ext[0] != '.' || ext.find('.', 1) != std::string_view::npos)) return false;
  const std::size_t dot = name.rfind('.', marker - 1);
  if (dot == std::string_view::npos || dot == 0) return false;
  const std::string_view id = name.substr(dot + 1, marker - dot - 1);
  const std::size_t dash = id.find('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 == id.size()) return false;
  for (std::size_t i = 0; i < id.size(); ++i)
    if (i != dash && (id[i] < '0' || id[i] > '9')) return false;
  return true;
}

namespace {
long temporary_pid(std::string_view name) {
  const std::size_t marker = name.rfind(temporary_marker);
  const std::size_t dot = name.rfind('.', marker - 1);
  long pid = 0;
  for (std::size_t i = dot + 1; i < name.size() && name[i] != '-' && pid < 1'000'000'000; ++i)
    pid = pid * 10 + (name[i] - '0');
  return pid;
}
}  // namespace

std::size_t remove_stale_temporaries(const std::filesystem::path& folder) {
  std::error_code ec;
  std::size_t removed = 0;
  std::filesystem::directory_iterator it(folder, ec);
  if (ec) return 0;  // no folder: nothing stale
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (!is_temporary_name(name)) continue;
    const long pid = temporary_pid(name);
    // A running process of that id (ours included) may still be writing it.
    if (pid == static_cast<long>(getpid()) ||
        (pid > 0 && pid <= 4'194'304 &&
         (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)))
      continue;
    std::error_code rm;
    std::filesystem::remove(it->path(), rm);
    if (rm)
      throw OutputError(fmt::format("{}: cannot remove a stale temporary file: {}",
                                    it->path().string(), rm.message()));
    ++removed;
  }
  return removed;
}

}  // namespace aeoss
