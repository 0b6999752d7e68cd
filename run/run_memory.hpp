// What an ensemble run holds per sample until it ends, and the refusal of a
// run that cannot fit in the machine's memory (README, "Memory"). The
// summary and events are streamed to their files as batches finish; what
// stays per sample is what the statistics and impacts.vtp are computed from
// at the end. A run whose sample count would not fit is refused before any
// output is made, instead of ending in std::bad_alloc after creating its folder.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace dtraj {

struct Case;

// Bytes held per sample by a run of `c`, by what holds them (an estimate
// from the types' sizes, checked against measured peaks in the tests).
struct SampleBytes {
  std::size_t stations = 0;    // the statistics' copy of the envelope stations (float each)
  std::size_t statistics = 0;  // the statistics' per-sample records, contact points (kContactsPerSample), group lists
  std::size_t paraview = 0;    // the points of impacts.vtp (contacts and ground ends)
  std::size_t total() const { return stations + statistics + paraview; }
};

// Contacts budgeted per sample of a case with facility surfaces (the pad
// demo, a deck, tower and vehicle with rebounds, averages 3.1: 6283 contacts
// of 2000 samples).
inline constexpr std::size_t kContactsPerSample = 4;

// Share of the memory limit (MemoryLimitBytes) a run may plan to hold.
inline constexpr double kMemoryFraction = 0.5;

SampleBytes BytesPerSample(const Case& c);

// Physical memory of this machine [bytes] (sysconf), 0 if unknown.
std::uint64_t PhysicalMemoryBytes();
// The cgroup v2 limit of this process [bytes]: /sys/fs/cgroup/memory.max
// when it holds a number, 0 if it says "max", is absent or unreadable.
std::uint64_t CgroupMemoryBytes();
// The address-space limit of this process [bytes] (getrlimit RLIMIT_AS), 0 if unlimited.
std::uint64_t AddressSpaceLimitBytes();

// The memory a run may count on: the smallest of the physical memory, the
// cgroup's limit and RLIMIT_AS, each 0 when unknown or unlimited (all 0: 0, no check).
std::uint64_t MemoryLimitBytes(std::uint64_t physical, std::uint64_t cgroup, std::uint64_t address_space);
// MemoryLimitBytes of this process.
std::uint64_t MemoryLimitBytes();

// Throws std::runtime_error with a one-line message when `samples` samples
// of `c` need more than kMemoryFraction of `memory_bytes` (0: no check),
// saying how many fit.
void CheckEnsembleFits(const Case& c, std::uint64_t samples, std::uint64_t memory_bytes);

}  // namespace dtraj
