// Bounding-volume hierarchy over axis-aligned boxes: the obstacle broadphase. Built top-down by
// median splits along the longest axis of the box centres (O(m log m)), so its depth is
// log2(m / leaf) + 1 whatever the layout; a range query visits O(log m + hits) nodes. Static
// obstacles are built once; moving ones are rebuilt every step (see Simulator), which for a few
// hundred boxes costs less than refitting bookkeeping would save.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "iapf/box.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
class BoxTree {
 public:
  /// Sizes every buffer for up to m boxes: build() with m or fewer allocates nothing.
  void reserve(std::size_t m) {
    nodes_.reserve(2 * m + 1);
    items_.reserve(m);
    boxes_.reserve(m);
    centres_.reserve(m);
  }

  /// Builds over box(0) .. box(m - 1) (ids are those indices). Empty boxes are left out.
  template <class BoxOf>
  void build(std::size_t m, BoxOf&& box) {
    nodes_.clear();
    items_.clear();
    boxes_.resize(m);
    centres_.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      boxes_[i] = box(i);
      if (boxes_[i].empty()) continue;
      centres_[i] = boxes_[i].centre();
      items_.push_back(static_cast<std::uint32_t>(i));
    }
    if (items_.empty()) return;
    nodes_.push_back({});
    split(0, 0, static_cast<std::uint32_t>(items_.size()));
  }

  /// Calls visit(id) for every box within distance `radius` of p (squared box distance <=
  /// radius^2), in an order fixed by the tree (callers that need index order sort the ids).
  template <class Visit>
  void for_each_within(const Vec3<S>& p, S radius, Visit&& visit) const {
    if (nodes_.empty()) return;
    const S r2 = radius * radius;
    std::uint32_t stack[kMaxDepth];
    unsigned top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!(n.box.squared_distance(p) <= r2)) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k)
          if (boxes_[items_[k]].squared_distance(p) <= r2)
            visit(static_cast<std::size_t>(items_[k]));
        continue;
      }
      stack[top++] = n.first;  // children are adjacent: first, first + 1
      stack[top++] = n.first + 1;
    }
  }

  std::size_t size() const noexcept { return items_.size(); }
  const Box3<S>& box(std::size_t id) const noexcept { return boxes_[id]; }

 private:
  static constexpr std::uint32_t kLeaf = 4;  // boxes per leaf
  // Median splits halve the item count, so depth <= log2(2^32 / kLeaf) + 1 < 32; a stack of
  // 2 * depth suffices for the depth-first traversal.
  static constexpr unsigned kMaxDepth = 64;

  struct Node {
    Box3<S> box;
    std::uint32_t first = 0;  ///< leaf: first item; inner: index of the left child
    std::uint32_t count = 0;  ///< leaf: item count (> 0); inner: 0
  };

  void split(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
    Box3<S> bounds, centres;
    for (std::uint32_t k = begin; k < end; ++k) {
      bounds.extend(boxes_[items_[k]]);
      centres.extend(centres_[items_[k]]);
    }
    nodes_[node].box = bounds;
    if (end - begin <= kLeaf) {
      nodes_[node].first = begin;
      nodes_[node].count = end - begin;
      return;
    }
    int axis = 0;
    const Vec3<S> ext = centres.hi - centres.lo;
    if (ext[1] > ext[axis]) axis = 1;
    if (ext[2] > ext[axis]) axis = 2;
    const std::uint32_t mid = begin + (end - begin) / 2;
    // Ties broken by id: the tree, hence the visiting order, depends on the boxes only.
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       const S ca = centres_[a][axis], cb = centres_[b][axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[node].first = left;
    nodes_[node].count = 0;
    split(left, begin, mid);
    split(left + 1, mid, end);
  }

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> items_;
  std::vector<Box3<S>> boxes_;
  std::vector<Vec3<S>> centres_;
};

}  // namespace iapf
