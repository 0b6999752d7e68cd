// The heap bytes a set of vectors holds (their capacities), for the
// fields' memory figures (bytes per cell, bench/bench_field.cpp).
#pragma once

#include <cstddef>
#include <vector>

namespace dtraj {

template <class... T>
std::size_t HeapBytes(const std::vector<T>&... v) {
  return (std::size_t{0} + ... + (v.capacity() * sizeof(T)));
}

}  // namespace dtraj
