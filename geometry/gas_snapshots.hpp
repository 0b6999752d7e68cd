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
  std::size_t num_nodes() const { return packed_.empty() ? 0 : packed_[0].size() / kStride; }
  // The packed node values of one snapshot (kStride doubles per node).
  const double* packed(std::size_t snapshot) const { return packed_[snapshot].data(); }

  // sum_n w[n] g(node[n]) at time t (held constant before the first and after
  // the last snapshot); fills every GasSample member but cell_size_m.
  void Blend(double t_s, const std::int64_t* nodes, const double* w, int count, GasSample* out) const;

 private:
  std::vector<double> times_;
  std::vector<std::vector<double>> packed_;  // per snapshot, kStride doubles per node
};

}  // namespace dtraj
