// A bounding-volume hierarchy over axis-aligned boxes (cells of a CFD grid),
// answering "which boxes contain this point". The global fallback of point
// location when a walk from the body's last cell fails (a body entering the
// grid, a jump across blocks, a non-convex domain). CFD cells are strongly
// graded (wall cells microns thick, far-field cells metres), so a tree that
// splits at the median adapts where a uniform bin grid would not.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "kernel/quat.hpp"

namespace dtraj {

struct Box3 {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};

  void Grow(const Vec3d& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void Grow(const Box3& b) { Grow(b.lo); Grow(b.hi); }
  // `pad` widens the box on every side (absorbs round-off at cell faces).
  bool Contains(const Vec3d& p, double pad = 0) const {
    return p.x >= lo.x - pad && p.x <= hi.x + pad && p.y >= lo.y - pad && p.y <= hi.y + pad &&
           p.z >= lo.z - pad && p.z <= hi.z + pad;
  }
  bool Overlaps(const Box3& b) const {
    return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y && lo.z <= b.hi.z && b.lo.z <= hi.z;
  }
  bool Empty() const { return lo.x > hi.x; }
};

class BoxTree {
 public:
  BoxTree() = default;
  // Boxes are identified by their index in `boxes`; each is padded by a
  // relative `rel_pad` of its own diagonal.
  explicit BoxTree(std::vector<Box3> boxes, double rel_pad = 1e-9);

  // Calls visit(id) for every box containing p until visit returns true;
  // returns whether one did.
  template <class F>
  bool Query(const Vec3d& p, F&& visit) const {
    if (nodes_.empty() || !nodes_[0].box.Contains(p)) return false;
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (n.count > 0) {
        for (std::int32_t k = 0; k < n.count; ++k) {
          const std::int32_t id = ids_[static_cast<std::size_t>(n.first + k)];
          if (boxes_[static_cast<std::size_t>(id)].Contains(p) && visit(id)) return true;
        }
        continue;
      }
      for (std::int32_t c : {n.first, n.first + 1}) {
        if (nodes_[static_cast<std::size_t>(c)].box.Contains(p) && top < 64) stack[top++] = c;
      }
    }
    return false;
  }

  // Calls visit(id) for every box overlapping `b`.
  template <class F>
  void QueryBox(const Box3& b, F&& visit) const {
    if (nodes_.empty() || !nodes_[0].box.Overlaps(b)) return;
    std::vector<std::int32_t> stack{0};
    while (!stack.empty()) {
      const Node& n = nodes_[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      if (n.count > 0) {
        for (std::int32_t k = 0; k < n.count; ++k) {
          const std::int32_t id = ids_[static_cast<std::size_t>(n.first + k)];
          if (boxes_[static_cast<std::size_t>(id)].Overlaps(b)) visit(id);
        }
        continue;
      }
      for (std::int32_t c : {n.first, n.first + 1})
        if (nodes_[static_cast<std::size_t>(c)].box.Overlaps(b)) stack.push_back(c);
    }
  }

  const Box3& bounds() const { return nodes_.empty() ? empty_ : nodes_[0].box; }
  std::size_t size() const { return boxes_.size(); }
  // Heap bytes held (boxes, ids, nodes).
  std::size_t MemoryBytes() const;

 private:
  struct Node {
    Box3 box;
    std::int32_t first = 0;  // leaf: first index into ids_; inner: left child (right = first + 1)
    std::int32_t count = 0;  // leaf: number of boxes; inner: 0
  };
  void Build(std::int32_t node, std::int32_t begin, std::int32_t end);

  std::vector<Box3> boxes_;
  std::vector<std::int32_t> ids_;
  std::vector<Node> nodes_;
  Box3 empty_;
};

}  // namespace dtraj
