// The record spool (output/spool.hpp): what is put comes back by slot, from any thread,
// and the spool leaves no file behind in its folder, even while it is in use.
#include "output/spool.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../test_util.hpp"
#include "core/error.hpp"

using namespace aeoss;

TEST_CASE("a spool gives back each slot's text, put from several threads", "[spool]") {
  const auto dir = test::scratch_dir("spool");
  constexpr std::size_t slots = 400;
  auto text_of = [](std::size_t s) {
    return "{\"frame\": " + std::to_string(s) + ", \"pad\": \"" + std::string(s % 37, 'x') + "\"}";
  };
  {
    Spool spool(dir, slots);
    // No name in the folder while the spool is open: it was unlinked when created.
    CHECK(std::filesystem::is_empty(dir));
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k)
      threads.emplace_back([&, k] {
        // Each thread its own slots, in descending order, so offsets and slots differ.
        for (std::size_t s = slots; s-- > 0;)
          if (s % 4 == static_cast<std::size_t>(k)) spool.put(s, text_of(s));
      });
    for (auto& t : threads) t.join();
    for (std::size_t s = 0; s < slots; ++s) {
      INFO(s);
      CHECK(spool.get(s) == text_of(s));
    }
    CHECK(std::filesystem::is_empty(dir));
  }
  CHECK(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a spool refuses a slot never stored, a slot out of range and a missing folder",
          "[spool]") {
  const auto dir = test::scratch_dir("spool-bad");
  Spool spool(dir, 3);
  spool.put(0, "");  // an empty piece is stored, and comes back empty
  CHECK(spool.get(0).empty());
  CHECK_THROWS_AS((void)spool.get(1), OutputError);
  CHECK_THROWS_WITH((void)spool.get(1), Catch::Contains("piece 1 was never stored"));
  CHECK_THROWS(spool.put(3, "x"));
  CHECK_THROWS_WITH(Spool(dir / "missing", 1),
                    Catch::Contains("missing: record spool: cannot create"));
  std::filesystem::remove_all(dir);
}
