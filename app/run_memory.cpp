#include "app/run_memory.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/statistics.hpp"
#include "io/case_reader.hpp"
#include "io/dispersions.hpp"
#include "io/ensemble_writers.hpp"
#include "io/vtk_writers.hpp"
#include "kernel/ensemble.hpp"

namespace dtraj::cli {
namespace {

// A small heap block as glibc's malloc hands it out (a vector's or a long string's storage).
constexpr std::size_t kHeapBlock = 32;

// Text columns of the summary: id, debris, end_reason, release.
constexpr std::size_t kSummaryTextColumns = 4;

// Columns of the events table (io/event_writers.hpp).
constexpr std::size_t kEventColumns = 21;

// Values per point of impacts.vtp: x, y, z, sample, surface, kind, speed, energy.
constexpr std::size_t kImpactValues = 8;

std::string Gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  return buf;
}

}  // namespace

SampleBytes BytesPerSample(const Case& c) {
  const CaseSampleSource source(c);
  const std::size_t params = source.ParameterNames().size();
  const std::size_t columns = EnsembleSummaryColumns(source.ParameterNames()).size();
  const std::size_t stations = c.model.stations.enabled() ? static_cast<std::size_t>(c.model.stations.count) : 0;
  SampleBytes b;
  b.outcome = sizeof(SampleOutcome);
  b.stations = sizeof(float) * stations;
  // the row (its sample id "sample_K" and parameters on the heap), then the
  // writers' column copy (a double per column, a string per text column) and,
  // beside it, the HDF5 file image summary.h5 is built in (a double per
  // column, a global-heap entry per text value)
  b.summary = sizeof(EnsembleRow) + 2 * kHeapBlock + sizeof(double) * params +
              2 * sizeof(double) * columns + kSummaryTextColumns * (sizeof(std::string) + 2 * kHeapBlock);
  if (c.statistics.enabled) {
    // a record, its ground-end point, its index and hit flags, the member
    // lists of the groups (all, debris class, release) and the envelope's
    // deviations (per release and pooled), vectors grown up to twice
    b.statistics = sizeof(SampleRecord) + sizeof(ImpactRecord) + sizeof(std::int64_t) +
                   (c.surface_specs.size() + 1 + c.statistics.zones.size()) + 3 * 2 * sizeof(std::size_t) +
                   (stations > 0 ? 2 * 2 * sizeof(double) : 0);
  }
  if (!c.surface_specs.empty()) {
    // the sample's id in the events table; per contact the contact, its
    // statistics point, and the events writers' column copy and HDF5 image
    b.events = sizeof(std::string) + kHeapBlock +
               kContactsPerSample * (sizeof(SampleContact) + sizeof(ImpactRecord) + 2 * sizeof(double) * kEventColumns);
  }
  if (c.output.paraview) {
    // impacts.vtp: a point per contact and ground end, then its PolyData
    // (point, sample, surface, kind, speed, energy) and the XML text
    const std::size_t points = (c.surface_specs.empty() ? 0 : kContactsPerSample) + 1;
    b.paraview = points * (sizeof(ImpactPoint) + 2 * sizeof(double) * kImpactValues);
  }
  return b;
}

std::uint64_t PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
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
                           "this machine's " + Gigabytes(static_cast<double>(memory_bytes)) + " of memory: at most " +
                           std::to_string(fit) + " samples fit in one run");
}

}  // namespace dtraj::cli
