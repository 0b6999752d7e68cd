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
    const std::uint64_t h = dtraj::PartChecksum(std::string_view(bytes).substr(0, bytes.size() - 8));
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  }
  dtraj::fuzz::Accepts([&] { (void)dtraj::DecodePart(bytes, "part.bin"); });
  return 0;
}
