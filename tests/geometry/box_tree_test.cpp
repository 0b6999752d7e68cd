// The box tree's queries and its memory.
#include "geometry/box_tree.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

namespace dtraj {
namespace {

TEST_CASE("box tree: finds every box holding a point, and holds no more nodes than its median splits make") {
  // 1000 unit boxes in a row: 256 leaves of 3 or 4 boxes (511 nodes), more than 2 n / 4 + 2
  const int n = 1000;
  std::vector<Box3> boxes(n);
  for (int k = 0; k < n; ++k) {
    const double x = k;
    boxes[static_cast<std::size_t>(k)].Grow(Vec3d{x, 0, 0});
    boxes[static_cast<std::size_t>(k)].Grow(Vec3d{x + 1, 1, 1});
  }
  const BoxTree tree(boxes);
  std::vector<std::int32_t> hits;
  tree.Query({417.5, 0.5, 0.5}, [&](std::int32_t id) {
    hits.push_back(id);
    return false;
  });
  CHECK(hits == std::vector<std::int32_t>{417});
  const std::size_t node_bytes = sizeof(Box3) + 2 * sizeof(std::int32_t);
  CHECK(tree.MemoryBytes() <= n * (sizeof(Box3) + sizeof(std::int32_t)) + 511 * node_bytes);
}

}  // namespace
}  // namespace dtraj
