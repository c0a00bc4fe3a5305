#include "output/spool.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "output/atomic_file.hpp"

namespace aeoss {

namespace {

[[noreturn]] void fail(const std::filesystem::path& folder, const std::string& what) {
  throw OutputError(
      fmt::format("{}: record spool: {}: {}", folder.string(), what, std::strerror(errno)));
}

}  // namespace

Spool::Spool(const std::filesystem::path& folder, std::size_t slots)
    : folder_(folder), extents_(slots) {
  const std::filesystem::path file = temporary_beside(folder / "records.spool");
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd_ < 0) fail(folder_, "cannot create");
  if (::unlink(file.c_str()) != 0) {
    const int saved = errno;
    ::close(fd_);
    errno = saved;
    fail(folder_, "cannot unlink " + file.filename().string());
  }
}

Spool::~Spool() {
  if (fd_ >= 0) ::close(fd_);
}

void Spool::put(std::size_t slot, std::string_view text) {
  std::uint64_t offset = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    offset = end_;
    end_ += text.size();
  }
  const char* p = text.data();
  std::size_t left = text.size();
  std::uint64_t at = offset;
  while (left > 0) {
    const ssize_t n = ::pwrite(fd_, p, left, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      fail(folder_, "write failed");
    }
    p += n;
    at += static_cast<std::uint64_t>(n);
    left -= static_cast<std::size_t>(n);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  extents_.at(slot) = {offset, text.size(), true};
}

std::string Spool::get(std::size_t slot) const {
  const Extent& e = extents_.at(slot);
  if (!e.stored) {
    errno = ENOENT;
    fail(folder_, fmt::format("piece {} was never stored", slot));
  }
  std::string text(e.size, '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n =
        ::pread(fd_, text.data() + done, text.size() - done, static_cast<off_t>(e.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail(folder_, "read failed");
    }
    done += static_cast<std::size_t>(n);
  }
  return text;
}

}  // namespace aeoss
