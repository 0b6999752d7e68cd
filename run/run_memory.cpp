#include "run/run_memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/ensemble.hpp"
#include "run/statistics.hpp"

namespace dtraj {
namespace {

// Values per point of impacts.vtp: x, y, z, sample, surface, kind, speed, energy.
constexpr std::size_t kImpactValues = 8;

std::string Gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  return buf;
}

}  // namespace

SampleBytes BytesPerSample(const Case& c) {
  // The summary and the events are streamed to their files batch by batch
  // (run/run_outputs.hpp RunFolderWriter): a sample's outcome, summary row
  // and events live only while its batch is written. What stays until the
  // run ends is what the statistics and impacts.vtp are computed from.
  const std::size_t stations = c.model.stations.enabled() ? static_cast<std::size_t>(c.model.stations.count) : 0;
  const std::size_t contacts = c.surface_specs.empty() ? 0 : kContactsPerSample;
  SampleBytes b;
  if (c.statistics.enabled) {
    b.stations = sizeof(float) * stations;
    // a record, its ground-end point, its index and hit flags, the member
    // lists of the groups (all, debris class, release) and the envelope's
    // deviations (per release and pooled), vectors grown up to twice; per
    // contact its statistics point
    b.statistics = 2 * sizeof(SampleRecord) + sizeof(ImpactRecord) + sizeof(std::int64_t) +
                   (c.surface_specs.size() + 1 + c.statistics.zones.size()) + 3 * 2 * sizeof(std::size_t) +
                   (stations > 0 ? 2 * 2 * sizeof(double) : 0) + contacts * 2 * sizeof(ImpactRecord);
    // the 3-DOF shadow: its records, ground ends and contacts as the 6-DOF's,
    // and at the end both modes' event flags and the pair's sample number
    if (c.statistics.shadow_3dof)
      b.statistics += 2 * sizeof(SampleRecord) + sizeof(ImpactRecord) + contacts * 2 * sizeof(ImpactRecord) +
                      2 * (2 * c.surface_specs.size() + 1 + c.statistics.zones.size() + kNumLaneStatus) +
                      sizeof(std::int64_t) + 1;
    // the drivers of each event: the drawn parameters, release and class (a
    // double each, the vector grown up to twice)
    if (c.monte_carlo.enabled) b.statistics += 2 * sizeof(double) * DriverColumnsOf(c, CaseSampleSource(c)).names.size();
  }
  if (c.output.paraview) {
    // impacts.vtp: a point per contact and ground end (vector grown up to
    // twice), then its PolyData (point, sample, surface, kind, speed, energy)
    const std::size_t points = contacts + 1;
    b.paraview = points * (2 * sizeof(ImpactPoint) + 2 * sizeof(double) * kImpactValues);
  }
  return b;
}

std::uint64_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t CgroupMemoryBytes() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string word;
  if (!(in >> word)) return 0;
  std::uint64_t bytes = 0;  // "max" (no limit) is not a number: 0
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), bytes);
  return ec == std::errc() && end == word.data() + word.size() ? bytes : 0;
}

std::uint64_t AddressSpaceLimitBytes() {
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0;
  return static_cast<std::uint64_t>(r.rlim_cur);
}

std::uint64_t MemoryLimitBytes(std::uint64_t physical, std::uint64_t cgroup, std::uint64_t address_space) {
  std::uint64_t limit = 0;
  for (const std::uint64_t m : {physical, cgroup, address_space}) {
    if (m > 0 && (limit == 0 || m < limit)) limit = m;
  }
  return limit;
}

std::uint64_t MemoryLimitBytes() {
  return MemoryLimitBytes(PhysicalMemoryBytes(), CgroupMemoryBytes(), AddressSpaceLimitBytes());
}

void CheckEnsembleFits(const Case& c, std::uint64_t samples, std::uint64_t memory_bytes) {
  if (memory_bytes == 0) return;
  const std::size_t per = BytesPerSample(c).total();
  const double budget = kMemoryFraction * static_cast<double>(memory_bytes);
  const double need = static_cast<double>(samples) * static_cast<double>(per);
  if (need <= budget) return;
  const auto fit = static_cast<std::uint64_t>(std::floor(budget / static_cast<double>(per)));
  throw std::runtime_error(c.path + ": " + std::to_string(samples) + " samples need about " + Gigabytes(need) + " (" +
                           std::to_string(per) + " bytes per sample, held until the run ends), more than half of " +
                           "the " + Gigabytes(static_cast<double>(memory_bytes)) + " this run may use (the " +
                           "smallest of the physical memory, the cgroup's memory.max and RLIMIT_AS): at most " +
                           std::to_string(fit) + " samples fit in one run");
}

}  // namespace dtraj
