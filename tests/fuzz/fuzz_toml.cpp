// libFuzzer target: the TOML reader's cutting of large documents into pieces
// (`toml_piece_starts`, `read_toml_text_in_pieces`). The text is read whole and in
// pieces of at least 16 bytes; both must give the same error, or list as the same
// document, every position included. A difference is a finding (abort).
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/toml_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aeoss;
  const std::string_view text = fuzz::as_text(data, size);
  auto listing = [&](std::size_t min_piece_bytes) {
    try {
      return "ok\n" + read_toml_text_in_pieces(text, "f.toml", min_piece_bytes).document_listing();
    } catch (const InputError& e) {
      return "error\n" + std::string(e.what());
    }
  };
  const std::string whole = listing(std::numeric_limits<std::size_t>::max());
  const std::string cut = listing(16);
  if (whole != cut) {
    std::fprintf(stderr, "fuzz: the text read in pieces differs from the text read whole\n");
    std::abort();
  }
  return 0;
}
