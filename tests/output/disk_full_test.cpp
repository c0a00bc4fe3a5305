// Writes that fail part-way (a full disk, a failed close) without a full disk: the
// system calls are replaced by ones that run out of room after a budget of bytes.
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <linux/magic.h>
#include <sys/mman.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <fstream>
#include <iterator>

#include "../test_util.hpp"
#include "core/error.hpp"
#include "output/atomic_file.hpp"
#include "output/output.hpp"
#include "output/png.hpp"

using namespace aeoss;

namespace {

std::size_t budget = 0;    // bytes the "disk" still takes
bool fail_close = false;   // close() reports EIO (as NFS does for a delayed write error)
std::size_t accepted = 0;  // bytes written by the last run

ssize_t faulty_write(int fd, const void* data, std::size_t size) {
  if (budget == 0) {
    errno = ENOSPC;
    return -1;
  }
  const std::size_t n = std::min(size, budget);  // a short write first, as a real disk does
  budget -= n;
  accepted += n;
  return ::write(fd, data, n);
}
int faulty_close(int fd) {
  const int r = ::close(fd);
  if (fail_close) {
    errno = EIO;
    return -1;
  }
  return r;
}
int plain_open(const char* path, int flags, mode_t mode) { return ::open(path, flags, mode); }
constexpr FileCalls faulty{plain_open, faulty_write, faulty_close};

struct FaultyDisk {
  FaultyDisk(std::size_t bytes, bool close_fails) {
    budget = bytes;
    fail_close = close_fails;
    accepted = 0;
    set_file_calls(&faulty);
  }
  ~FaultyDisk() { set_file_calls(nullptr); }
};

std::string contents(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t entries(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

DisplayImage noisy_frame(int bits) {
  DisplayImage d{Image<std::uint16_t>(64, 48), bits};
  std::uint32_t x = 12345;
  for (auto& p : d.levels.pixels) {
    x = x * 1664525u + 1013904223u;
    p = static_cast<std::uint16_t>((x >> 8) % (1u << bits));
  }
  return d;
}

}  // namespace

TEST_CASE("a write that runs out of room leaves the earlier file and no temporary",
          "[output][disk-full]") {
  const auto dir = test::scratch_dir("disk-full");
  for (ImageFormat format :
       {ImageFormat::png8, ImageFormat::png16, ImageFormat::tiff, ImageFormat::exr}) {
    const auto file = dir / ("frame_0001" + std::string(extension(format)));
    std::filesystem::remove(file);
    const DisplayImage image = noisy_frame(format == ImageFormat::png8 ? 8 : 16);
    write_frame(file, image, format, "{\"frame\":1}");
    const std::string whole = contents(file);
    REQUIRE(whole.size() > 1000);
    { std::ofstream(file, std::ios::binary) << "what the user had"; }
    // Out of room at the start, after one byte, half-way, one byte short; then a
    // failed close with room for everything.
    for (std::size_t room : {std::size_t{0}, std::size_t{1}, whole.size() / 2, whole.size() - 1}) {
      INFO(to_string(format) << ": room for " << room << " of " << whole.size() << " bytes");
      FaultyDisk disk(room, false);
      try {
        write_frame(file, image, format, "{\"frame\":1}");
        FAIL("no error");
      } catch (const OutputError& e) {
        CHECK_THAT(e.what(),
                   Catch::Contains(file.string()) && Catch::Contains("No space left on device"));
      }
      CHECK(accepted == room);
      CHECK(contents(file) == "what the user had");
      CHECK(entries(dir) == 1);  // the temporary file is gone
    }
    {
      FaultyDisk disk(whole.size() * 2, true);
      CHECK_THROWS_WITH(write_frame(file, image, format, "{\"frame\":1}"),
                        Catch::Contains("close failed: Input/output error"));
      CHECK(contents(file) == "what the user had");
      CHECK(entries(dir) == 1);
    }
    {
      FaultyDisk disk(whole.size(), false);  // exactly enough room
      write_frame(file, image, format, "{\"frame\":1}");
      CHECK(contents(file) == whole);
    }
    std::filesystem::remove(file);
  }
}

TEST_CASE("text written atomically stops cleanly on a full disk", "[output][disk-full]") {
  const auto dir = test::scratch_dir("disk-full-text");
  const std::string text(200000, 'x');  // larger than the write buffer
  write_text_atomically(dir / "manifest.json", "old");
  for (std::size_t room : {std::size_t{0}, std::size_t{65536}, std::size_t{199999}}) {
    FaultyDisk disk(room, false);
    CHECK_THROWS_AS(write_text_atomically(dir / "manifest.json", text), OutputError);
    CHECK(contents(dir / "manifest.json") == "old");
    CHECK(entries(dir) == 1);
  }
  write_text_atomically(dir / "manifest.json", text);
  CHECK(contents(dir / "manifest.json") == text);
}

TEST_CASE("libspng's PNG frames decode to exactly the frame's levels and description",
          "[output][png]") {
  const auto dir = test::scratch_dir("png-pixels");
  for (int bits : {8, 16}) {
    const DisplayImage image = noisy_frame(bits);
    const auto file = dir / (bits == 8 ? "a.png" : "b.png");
    const std::string description = R"({"frame":7,"sequence":"naïve"})";
    write_frame(file, image, bits == 8 ? ImageFormat::png8 : ImageFormat::png16, description);
    auto in = OIIO::ImageInput::open(file.string());
    REQUIRE(in);
    CHECK(in->spec().get_string_attribute("ImageDescription") == description);
    CHECK(in->spec().format == (bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16));
    if (bits == 8) {
      std::vector<std::uint8_t> px(image.levels.size());
      REQUIRE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, px.data()));
      for (std::size_t i = 0; i < px.size(); ++i)
        if (px[i] != image.display8(i)) FAIL("pixel " << i << ": " << int(px[i]));
    } else {
      std::vector<std::uint16_t> px(image.levels.size());
      REQUIRE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT16, px.data()));
      for (std::size_t i = 0; i < px.size(); ++i)
        if (px[i] != image.display16(i)) FAIL("pixel " << i << ": " << px[i]);
    }
  }
}

TEST_CASE("temporary names are recognised and stale ones removed", "[output]") {
  CHECK(is_temporary_name(".frame_0001.1234-0.tmp.png"));
  CHECK(is_temporary_name(".manifest.99-12.tmp.json"));
  CHECK_FALSE(is_temporary_name("frame_0001.png"));
  CHECK_FALSE(is_temporary_name(".frame_0001.png"));
  CHECK_FALSE(is_temporary_name(".frame_0001.12x-0.tmp.png"));
  CHECK_FALSE(is_temporary_name(".frame_0001.1234-0.tmp.png.keep"));
  const auto dir = test::scratch_dir("stale");
  const std::string mine = ".frame_0002." + std::to_string(getpid()) + "-0.tmp.png";
  for (const std::string name :
       {".frame_0001.4194303-7.tmp.png", mine.c_str(), ".keep", "frame_0003.png"})
    std::ofstream(dir / name) << "x";
  CHECK(remove_stale_temporaries(dir) == 1);
  CHECK_FALSE(std::filesystem::exists(dir / ".frame_0001.4194303-7.tmp.png"));
  CHECK(std::filesystem::exists(dir / mine));  // this process is alive: not stale
  CHECK(std::filesystem::exists(dir / ".keep"));
  CHECK(std::filesystem::exists(dir / "frame_0003.png"));
}

namespace {
/// Pages of `file` in the page cache, and its pages in all (mincore over a mapping).
std::pair<std::size_t, std::size_t> cached_pages(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  REQUIRE(fd >= 0);
  const auto size = static_cast<std::size_t>(std::filesystem::file_size(file));
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
  ::close(fd);
  REQUIRE(map != MAP_FAILED);
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> in((size + page - 1) / page);
  REQUIRE(::mincore(map, size, in.data()) == 0);
  ::munmap(map, size);
  std::size_t cached = 0;
  for (unsigned char c : in) cached += c & 1u;
  return {cached, in.size()};
}
}  // namespace

TEST_CASE("large files are streamed: a file's cached pages are dropped some files later",
          "[output]") {
  const auto dir = test::scratch_dir("streamed");
  struct statfs fs {};
  REQUIRE(::statfs(dir.c_str(), &fs) == 0);
  if (fs.f_type == TMPFS_MAGIC) {
    WARN("the scratch folder is on tmpfs, whose pages are never dropped: not checked");
    return;
  }
  const std::vector<char> bytes(streamed_file_bytes, 'x');
  {
    // The control: a file system that ignores the advice (some overlays) is not checked.
    const auto control = dir / "control.bin";
    std::ofstream(control, std::ios::binary).write(bytes.data(), 4096 * 4);
    const int fd = ::open(control.c_str(), O_RDONLY);
    REQUIRE(fd >= 0);
    REQUIRE(::fsync(fd) == 0);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
    if (cached_pages(control).first > 0) {
      WARN("this file system keeps pages it is advised to drop: not checked");
      return;
    }
  }
  // Below the size, and at it: the first stays cached, the second is dropped once it is
  // written back (made sure of here) and `streamed_kept` (8) more have been written.
  const std::vector<char> small(streamed_file_bytes - 1, 'y');
  write_bytes_atomically(dir / "small.bin", small.data(), small.size());
  write_bytes_atomically(dir / "first.bin", bytes.data(), bytes.size());
  for (const char* name : {"small.bin", "first.bin"}) {
    const int fd = ::open((dir / name).c_str(), O_RDONLY);
    REQUIRE(fd >= 0);
    REQUIRE(::fsync(fd) == 0);
    ::close(fd);
  }
  CHECK(cached_pages(dir / "first.bin").first == cached_pages(dir / "first.bin").second);
  for (int k = 0; k < 7; ++k)
    write_bytes_atomically(dir / ("next" + std::to_string(k) + ".bin"), bytes.data(), bytes.size());
  CHECK(cached_pages(dir / "first.bin").first > 0);  // seven later files: still kept
  write_bytes_atomically(dir / "eighth.bin", bytes.data(), bytes.size());
  CHECK(cached_pages(dir / "first.bin").first == 0);
  CHECK(cached_pages(dir / "small.bin").first == cached_pages(dir / "small.bin").second);
  // What was written is what is read.
  std::ifstream in(dir / "first.bin", std::ios::binary);
  const std::string back{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(back == std::string(bytes.begin(), bytes.end()));
  std::filesystem::remove_all(dir);
}
