// Counter-based random numbers for reproducible ensembles (docs/case_format.md, "Reproducibility").
//
// Philox4x32-10 (Salmon, Moraes, Dror and Shaw, "Parallel random numbers: as
// easy as 1, 2, 3", SC 2011; the Random123 library) maps a 128-bit counter and
// a 64-bit key to 128 random bits with no state in between, so the numbers of
// sample k are a pure function of (seed, k): whatever the thread count, tile
// size or lane width, and sample k can be replayed alone.
//
// SampleRng keys Philox with the ensemble seed and runs its counter over
// (block, stream, sample): sample k's draws depend only on (seed, k, stream)
// and their order within that stream. Several streams per sample let each
// dispersed quantity draw from its own sequence (model/dispersion_spec.hpp), so that
// adding or removing one dispersion leaves the draws of the others unchanged.
#pragma once

#include <array>
#include <cstdint>

namespace dtraj {

using Philox4x32Counter = std::array<std::uint32_t, 4>;
using Philox4x32Key = std::array<std::uint32_t, 2>;

// Philox4x32 with `rounds` rounds (Random123's philox4x32_R): the known-answer
// vectors of Random123's tests/kat_vectors hold for rounds = 10.
constexpr Philox4x32Counter Philox4x32R(int rounds, Philox4x32Counter ctr, Philox4x32Key key) {
  constexpr std::uint32_t kM0 = 0xD2511F53u, kM1 = 0xCD9E8D57u;  // multipliers
  constexpr std::uint32_t kW0 = 0x9E3779B9u, kW1 = 0xBB67AE85u;  // Weyl key bumps (golden ratio, sqrt(3) - 1)
  for (int r = 0; r < rounds; ++r) {
    if (r > 0) {
      key[0] += kW0;
      key[1] += kW1;
    }
    const std::uint64_t p0 = static_cast<std::uint64_t>(kM0) * ctr[0];
    const std::uint64_t p1 = static_cast<std::uint64_t>(kM1) * ctr[2];
    ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
           static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
  }
  return ctr;
}

constexpr Philox4x32Counter Philox4x32_10(const Philox4x32Counter& ctr, const Philox4x32Key& key) {
  return Philox4x32R(10, ctr, key);
}

// The top 53 bits of u as a double in [0, 1): k 2^-53 with k in [0, 2^53).
constexpr double U64ToUniform01(std::uint64_t u) { return static_cast<double>(u >> 11) * 0x1.0p-53; }

// The random stream of one sample. Philox key = the seed (low word, high
// word); counter = (block, stream, sample low word, sample high word). Each
// block gives two 64-bit numbers (word 0 | word 1 << 32, then words 2 and 3).
// A stream holds 2^33 numbers before it repeats, far beyond any sample's needs.
class SampleRng {
 public:
  SampleRng(std::uint64_t seed, std::uint64_t sample, std::uint32_t stream = 0)
      : key_{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)},
        ctr_{0u, stream, static_cast<std::uint32_t>(sample), static_cast<std::uint32_t>(sample >> 32)} {}

  // The next 64 random bits.
  std::uint64_t NextU64() {
    if (next_ >= 2) {
      block_ = Philox4x32_10(ctr_, key_);
      ++ctr_[0];
      next_ = 0;
    }
    const int i = 2 * next_++;
    return static_cast<std::uint64_t>(block_[static_cast<std::size_t>(i)]) |
           (static_cast<std::uint64_t>(block_[static_cast<std::size_t>(i + 1)]) << 32);
  }

  // Uniform on [0, 1) with 53 random bits (one NextU64).
  double Uniform01() { return U64ToUniform01(NextU64()); }

  // Standard normal by the Box-Muller transform, sqrt(-2 ln u1) cos(2 pi u2)
  // with u1 in (0, 1] and u2 in [0, 1): two uniforms per call, the sine
  // partner discarded, so every call consumes the same amount of the stream.
  double Normal();

 private:
  Philox4x32Key key_;
  Philox4x32Counter ctr_;
  Philox4x32Counter block_{};
  int next_ = 2;  // 64-bit numbers of block_ already used (2: none left)
};

// Standard normal distribution function Phi(x) = erfc(-x / sqrt 2) / 2,
// accurate in relative terms in the lower tail down to x = -37.5.
double StandardNormalCdf(double x);

// Its inverse: x with Phi(x) = p, for p in (0, 1) (-inf at 0, +inf at 1).
// Acklam's rational approximation (relative error 1.2e-9) refined by one
// Halley step on erfc, to about 1e-15 relative over the whole range.
double StandardNormalQuantile(double p);

}  // namespace dtraj
