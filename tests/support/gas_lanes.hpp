// The batch field interface as the tests compare it with Sample: the lanes'
// gas states of one FlowField::SampleLanes call, as GasSamples.
#pragma once

#include <vector>

#include "kernel/flow_field.hpp"

namespace dtraj::test {

inline void SampleLanes(const FlowField& f, int n, const double* x, const double* y, const double* z,
                        const double* t, FieldHint* hints, GasSample* out, bool* inside) {
  std::vector<double> values(static_cast<std::size_t>(GasLanes::kQuantities * n));
  const GasLanes lanes{values.data(), n, inside};
  f.SampleLanes(n, x, y, z, t, hints, lanes);
  for (int i = 0; i < n; ++i) out[i] = lanes.Get(i);
}

}  // namespace dtraj::test
