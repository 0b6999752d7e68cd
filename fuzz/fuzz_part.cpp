// Part files of distributed and resumed runs (run/shards.hpp DecodePart):
// raw bytes as a resume or a merge reads them. The input's last 8 bytes are
// first replaced by the checksum of the rest, as a sound writer makes it, so
// that the mutations reach the decoder behind the checksum (a damaged
// checksum alone is refused first, and tests/run/shards_test.cpp covers it).
#include <cstring>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "run/shards.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() >= 8) {
    std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64, as run/shards.cpp
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
      h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ull;
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  }
  dtraj::fuzz::Accepts([&] { (void)dtraj::DecodePart(bytes, "part.bin"); });
  return 0;
}
