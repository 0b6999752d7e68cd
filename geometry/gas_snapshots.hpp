// The gas state of a field at its snapshot times t_k, packed for
// interpolation, and linear interpolation in time between snapshots (a
// lift-off plume changes as the vehicle rises). Shared by the structured and
// unstructured fields.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/gas_nodes.hpp"
#include "kernel/flow_field.hpp"

namespace dtraj {

template <class Tag>
struct GasSnapshotsLanes;

// Eight doubles on one 64-byte cache line: the unit of packed tables, so
// that a node's gas state (or a batch cell's record, which a lane group
// loads as transposed rows, LoadRows8) costs one line, never two.
struct alignas(64) CacheRow {
  double v[8];
};
static_assert(sizeof(CacheRow) == 8 * sizeof(double));

class GasSnapshots {
 public:
  // Node values in one cache line: rho, p, T, a, vx, vy, vz, (unused).
  static constexpr int kStride = 8;

  GasSnapshots() = default;
  // Snapshots in increasing time; each holds the nodes of every block in the
  // grid's order (blocks concatenated). Throws std::invalid_argument on
  // unsorted times or a node count that differs from `num_nodes`.
  void Add(double t_s, const NodalGas& gas, std::size_t node_offset, std::size_t num_nodes_total);

  std::size_t num_snapshots() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }
  std::size_t num_nodes() const { return num_nodes_; }
  // The packed node values of one snapshot (kStride doubles per node); the
  // snapshots follow each other in one array.
  const double* packed(std::size_t snapshot) const { return packed_[snapshot * num_nodes_].v; }
  // Heap bytes held (kStride doubles per node and snapshot, the times).
  std::size_t MemoryBytes() const;

  // sum_n w[n] g(node[n]) at time t (held constant before the first and after
  // the last snapshot); fills every GasSample member but cell_size_m.
  void Blend(double t_s, const std::int64_t* nodes, const double* w, int count, GasSample* out) const;

  // Blend for a lane group of `width` lanes (the batch paths' layout): lane
  // l blends nodes[k * width + l] (node ids as doubles) with weights
  // w[k * width + l] for k < count[l] at time t_s[l], rounding exactly as
  // Blend does, into lane first + l of `out` (rho to vz); lanes with count 0
  // get zeros.
  void BlendLanes(int width, const double* t_s, const int* count, const double* nodes, const double* w,
                  const GasLanes& out, int first) const;

 private:
  // The snapshots around t: k0 and the weight w1 of snapshot k0 + 1 (0: k0 alone).
  void Bracket(double t_s, std::size_t* k0, double* w1) const;
  // Blend and BlendLanes, compiled once per SIMD target (gas_snapshots.cpp).
  template <class Tag>
  friend struct GasSnapshotsLanes;

  std::vector<double> times_;
  std::size_t num_nodes_ = 0;
  std::vector<CacheRow> packed_;  // snapshot-major, one row per node
};

}  // namespace dtraj
