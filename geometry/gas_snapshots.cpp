// Gas snapshots: the packing (once) and the blends, compiled once per SIMD
// target and chosen at run time (kernel/dispatch.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "geometry/gas_snapshots.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "kernel/simd_lanes-inl.hpp"

#ifndef DTRAJ_GEOMETRY_GAS_SNAPSHOTS_SHARED_
#define DTRAJ_GEOMETRY_GAS_SNAPSHOTS_SHARED_

#include <algorithm>
#include <stdexcept>

#include "geometry/gas_snapshots.hpp"
#include "geometry/heap_bytes.hpp"

namespace dtraj {

void GasSnapshots::Add(double t_s, const NodalGas& gas, std::size_t node_offset, std::size_t num_nodes_total) {
  // A block-by-block build adds the same time repeatedly, filling one snapshot.
  if (times_.empty() || times_.back() != t_s) {
    if (!times_.empty() && !(t_s > times_.back()))
      throw std::invalid_argument("field snapshots must be given in increasing time (" + std::to_string(t_s) +
                                  " after " + std::to_string(times_.back()) + ")");
    if (!times_.empty() && num_nodes_total != num_nodes_)
      throw std::invalid_argument("field snapshot at t = " + std::to_string(t_s) + " has " +
                                  std::to_string(num_nodes_total) + " nodes, the first " + std::to_string(num_nodes_));
    times_.push_back(t_s);
    num_nodes_ = num_nodes_total;
    packed_.resize(times_.size() * num_nodes_, CacheRow{});
  }
  if (node_offset + gas.size() > num_nodes_total)
    throw std::invalid_argument("gas state has more nodes than the grid");
  CacheRow* dst = &packed_[(times_.size() - 1) * num_nodes_];
  for (std::size_t n = 0; n < gas.size(); ++n) {
    double* d = dst[node_offset + n].v;
    d[0] = gas.rho_kgpm3[n];
    d[1] = gas.p_Pa[n];
    d[2] = gas.T_K[n];
    d[3] = gas.a_mps[n];
    d[4] = gas.vx_mps[n];
    d[5] = gas.vy_mps[n];
    d[6] = gas.vz_mps[n];
  }
}

std::size_t GasSnapshots::MemoryBytes() const { return HeapBytes(times_, packed_); }

void GasSnapshots::Bracket(double t_s, std::size_t* k0, double* w1) const {
  *k0 = 0;
  *w1 = 0.0;
  const std::size_t ns = times_.size();
  if (ns > 1 && t_s > times_.front()) {
    if (t_s >= times_.back()) {
      *k0 = ns - 1;
    } else {
      *k0 = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t_s) - times_.begin()) - 1;
      *w1 = (t_s - times_[*k0]) / (times_[*k0 + 1] - times_[*k0]);
    }
  }
}

}  // namespace dtraj
#endif  // DTRAJ_GEOMETRY_GAS_SNAPSHOTS_SHARED_

HWY_BEFORE_NAMESPACE();
namespace dtraj {

// This target's blends: its friend access reads the packed rows.
template <>
struct GasSnapshotsLanes<hwy::HWY_NAMESPACE::ScalableTag<double>> {
  using G = GasSnapshots;
  static constexpr int kStride = G::kStride;

// A node's values fill one cache line: accumulate them as whole vectors
// (Mul then Add, never fused, so every build rounds the same way). Node k
// and its weight are nodes[k * stride], w[k * stride].
template <class Node>
static void Accumulate(const G& g_, double t_s, const Node* nodes, const double* w, int count, int stride,
                       double* row) {
  namespace hn = hwy::HWY_NAMESPACE;
  // Bracket t between snapshots k0 and k0 + 1 with weight w1 on the later one
  // (a steady field has one snapshot: no call).
  std::size_t k0 = 0;
  double w1 = 0.0;
  if (g_.times_.size() > 1) g_.Bracket(t_s, &k0, &w1);
  const hn::CappedTag<double, kStride> d;  // at most one node per vector
  const std::size_t lanes = hn::Lanes(d), nvec = kStride / lanes;
  hn::Vec<decltype(d)> sum[kStride];
  for (std::size_t v = 0; v < nvec; ++v) sum[v] = hn::Zero(d);
  auto pass = [&](std::size_t k, auto weight) {
    const double* base = g_.packed(k);
    for (int n = 0; n < count; ++n) {
      const double* g = base + static_cast<std::int64_t>(nodes[n * stride]) * kStride;
      const auto wn = hn::Set(d, weight(w[n * stride]));
      for (std::size_t v = 0; v < nvec; ++v) sum[v] = hn::Add(sum[v], hn::Mul(wn, hn::Load(d, g + v * lanes)));
    }
  };
  if (w1 > 0) {
    const double w0 = 1.0 - w1;
    pass(k0, [w0](double x) { return w0 * x; });
    pass(k0 + 1, [w1](double x) { return w1 * x; });
  } else {
    pass(k0, [](double x) { return x; });  // snapshot k0 alone: its weight 1 - 0 is 1, and 1 * x is x
  }
  for (std::size_t v = 0; v < nvec; ++v) hn::StoreU(sum[v], d, row + v * lanes);
}

static void Blend(const G& g_, double t_s, const std::int64_t* nodes, const double* w, int count, GasSample* out) {
  HWY_ALIGN double row[kStride];
  Accumulate(g_, t_s, nodes, w, count, 1, row);
  out->rho_kgpm3 = row[0];
  out->p_Pa = row[1];
  out->T_K = row[2];
  out->a_mps = row[3];
  out->v_air_W = {row[4], row[5], row[6]};
}

// Lane by lane: a node's row is one vector already, so summing rows per lane
// costs fewer operations than transposing them across lanes would; the
// lanes' result rows are transposed once, into the quantities' arrays.
static void BlendLanes(const G& g_, int width, const double* t_s, const int* count, const double* nodes,
                       const double* w, const GasLanes& out, int first) {
  static_assert(kStride == 8 && GasLanes::kVz < kStride);
  constexpr int kMaxWidth = 16;
  HWY_ALIGN double rows[kMaxWidth][kStride];
  for (int l0 = 0; l0 < width; l0 += kMaxWidth) {
    const int m = std::min(kMaxWidth, width - l0);
    for (int l = 0; l < m; ++l) {
      if (count[l0 + l] > 0) {
        Accumulate(g_, t_s[l0 + l], nodes + l0 + l, w + l0 + l, count[l0 + l], width, rows[l]);
      } else {
        std::fill(rows[l], rows[l] + kStride, 0.0);
      }
    }
#if HWY_TARGET <= HWY_AVX3
    if (m == 8) {
      __m512d r[8], t[8];
      for (int l = 0; l < 8; ++l) r[l] = _mm512_loadu_pd(rows[l]);
      HWY_NAMESPACE::simd::Transpose8x8(r, t);
      for (int q = 0; q <= GasLanes::kVz; ++q) _mm512_storeu_pd(out.row(q) + first + l0, t[q]);
      continue;
    }
#endif
#if HWY_TARGET <= HWY_AVX2
    if (m == 4) {
      for (int half = 0; half < 2; ++half) {  // quantities 0-3, then 4-6
        __m256d r[4], t[4];
        for (int l = 0; l < 4; ++l) r[l] = _mm256_loadu_pd(rows[l] + 4 * half);
        HWY_NAMESPACE::simd::Transpose4x4(r, t);
        for (int q = 0; q < 4 && 4 * half + q <= GasLanes::kVz; ++q)
          _mm256_storeu_pd(out.row(4 * half + q) + first + l0, t[q]);
      }
      continue;
    }
#endif
    for (int q = 0; q <= GasLanes::kVz; ++q)
      for (int l = 0; l < m; ++l) out.at(q, first + l0 + l) = rows[l][q];
  }
}
};

namespace HWY_NAMESPACE {
using GasLanesOfTarget = GasSnapshotsLanes<hwy::HWY_NAMESPACE::ScalableTag<double>>;
void BlendGas(const GasSnapshots& g, double t_s, const std::int64_t* nodes, const double* w, int count,
              GasSample* out) {
  GasLanesOfTarget::Blend(g, t_s, nodes, w, count, out);
}
void BlendGasLanes(const GasSnapshots& g, int width, const double* t_s, const int* count, const double* nodes,
                   const double* w, const GasLanes& out, int first) {
  GasLanesOfTarget::BlendLanes(g, width, t_s, count, nodes, w, out, first);
}
}  // namespace HWY_NAMESPACE

}  // namespace dtraj
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace dtraj {

HWY_EXPORT(BlendGas);
HWY_EXPORT(BlendGasLanes);

void GasSnapshots::Blend(double t_s, const std::int64_t* nodes, const double* w, int count, GasSample* out) const {
  HWY_DYNAMIC_DISPATCH(BlendGas)(*this, t_s, nodes, w, count, out);
}

void GasSnapshots::BlendLanes(int width, const double* t_s, const int* count, const double* nodes, const double* w,
                              const GasLanes& out, int first) const {
  HWY_DYNAMIC_DISPATCH(BlendGasLanes)(*this, width, t_s, count, nodes, w, out, first);
}

}  // namespace dtraj
#endif  // HWY_ONCE
