#pragma once
/// A scratch file for text a run produces piece by piece and reads back once at its end
/// (the manifest records of the frames it wrote), so that what it keeps in memory does
/// not grow with the number of frames.
///
/// The file is created in the given folder under a temporary name
/// (output/atomic_file.hpp's pattern) and unlinked at once: it has no name while the run
/// uses it, and it disappears with the process however the process ends. `put` may be
/// called from several threads at once; each piece goes to its own slot.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace aeoss {

class Spool {
 public:
  /// A spool of `slots` pieces in `folder` (which must exist); an `OutputError` naming
  /// the folder when it cannot be created.
  Spool(const std::filesystem::path& folder, std::size_t slots);
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;
  ~Spool();

  /// Stores `text` as piece `slot` (each slot once); an `OutputError` when the write
  /// fails (a full disk, say), and nothing is stored.
  void put(std::size_t slot, std::string_view text);
  /// The text stored as piece `slot`; an `OutputError` when it was never stored or
  /// cannot be read back.
  [[nodiscard]] std::string get(std::size_t slot) const;

 private:
  struct Extent {
    std::uint64_t offset = 0;
    std::uint64_t size = 0;
    bool stored = false;
  };
  std::filesystem::path folder_;
  int fd_ = -1;
  std::mutex mutex_;
  std::uint64_t end_ = 0;
  std::vector<Extent> extents_;
};

}  // namespace aeoss
