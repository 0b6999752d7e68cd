#include "geometry/box_tree.hpp"

#include <algorithm>
#include <numeric>

#include "geometry/heap_bytes.hpp"

namespace dtraj {

namespace {
constexpr std::int32_t kLeafSize = 4;

double Axis(const Vec3d& v, int a) { return a == 0 ? v.x : (a == 1 ? v.y : v.z); }
}  // namespace

BoxTree::BoxTree(std::vector<Box3> boxes, double rel_pad) : boxes_(std::move(boxes)) {
  for (Box3& b : boxes_) {
    const double pad = rel_pad * Norm(b.hi - b.lo);
    b.lo = b.lo - Vec3d{pad, pad, pad};
    b.hi = b.hi + Vec3d{pad, pad, pad};
  }
  ids_.resize(boxes_.size());
  std::iota(ids_.begin(), ids_.end(), 0);
  if (boxes_.empty()) return;
  // Median splits halve every range until it holds at most kLeafSize boxes,
  // so the tree has at most 2 leaves - 1 nodes for the smallest power of two
  // of leaves that suffices; a shorter reserve would double the capacity.
  std::size_t leaves = 1;
  while (boxes_.size() > leaves * kLeafSize) leaves *= 2;
  nodes_.reserve(2 * leaves - 1);
  nodes_.emplace_back();
  Build(0, 0, static_cast<std::int32_t>(ids_.size()));
}

// Median split on the longest axis of the box centres: depth stays ~log2(n),
// well inside the fixed query stack.
void BoxTree::Build(std::int32_t node, std::int32_t begin, std::int32_t end) {
  Box3 box, centres;
  for (std::int32_t k = begin; k < end; ++k) {
    const Box3& b = boxes_[static_cast<std::size_t>(ids_[static_cast<std::size_t>(k)])];
    box.Grow(b);
    centres.Grow((b.lo + b.hi) * 0.5);
  }
  nodes_[static_cast<std::size_t>(node)].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[static_cast<std::size_t>(node)].first = begin;
    nodes_[static_cast<std::size_t>(node)].count = end - begin;
    return;
  }
  const Vec3d ext = centres.hi - centres.lo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const std::int32_t mid = begin + (end - begin) / 2;
  std::nth_element(ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end, [&](std::int32_t a, std::int32_t b) {
    const Box3& A = boxes_[static_cast<std::size_t>(a)];
    const Box3& B = boxes_[static_cast<std::size_t>(b)];
    return Axis(A.lo, axis) + Axis(A.hi, axis) < Axis(B.lo, axis) + Axis(B.hi, axis);
  });
  const auto left = static_cast<std::int32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[static_cast<std::size_t>(node)].first = left;
  nodes_[static_cast<std::size_t>(node)].count = 0;
  Build(left, begin, mid);
  Build(left + 1, mid, end);
}

std::size_t BoxTree::MemoryBytes() const { return HeapBytes(boxes_, ids_, nodes_); }

}  // namespace dtraj
