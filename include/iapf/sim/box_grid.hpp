// Column grid of boxes: the obstacle broadphase. Obstacles stand on the ground or float at any
// height, and a tall cylinder's box spans every altitude, which ruins the culling of a
// bounding-volume tree (the measurement that retired the tree is in docs/performance.md, "Design
// measurements"). Here each box is listed in every
// horizontal column it overlaps; a query reads the few columns around the query point and tests
// each listed box's exact box distance. Built in O(m + entries) by a counting sort; boxes that
// would cover more than kMaxColumns columns go to a short list checked by every query.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "iapf/box.hpp"
#include "iapf/sim/column_layout.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
class BoxGrid {
 public:
  /// Sizes the buffers for up to m boxes before build() allocates: `entries` column entries
  /// (default 4 per box; a box lists itself in at most kMaxColumns columns).
  void reserve(std::size_t m, std::size_t entries = 0) {
    boxes_.reserve(m);
    first_column_.reserve(m);
    start_.reserve(4 * m + 17);
    entries_.reserve(entries > 0 ? entries : 4 * m);
    large_.reserve(m);
  }
  static constexpr std::size_t kMaxColumns = 64;

  /// Lists box(0) .. box(m - 1) (ids: those indices) in columns of side `cell` (> 0). Empty boxes
  /// are left out. Allocates only when the reserved sizes are exceeded.
  template <class BoxOf>
  void build(std::size_t m, BoxOf&& box, S cell) {
    boxes_.resize(m);
    first_column_.resize(m);
    large_.clear();
    Box3<S> all;
    std::size_t present = 0;
    for (std::size_t i = 0; i < m; ++i) {
      boxes_[i] = box(i);
      if (boxes_[i].empty()) continue;
      all.extend(boxes_[i]);
      ++present;
    }
    bounds_ = all;
    grid_.fit(all, cell, 4.0 * static_cast<double>(present) + 16.0);
    const std::size_t columns = grid_.columns();
    start_.assign(columns + 1, 0);
    // Two passes: count, then place (ids ascending within each column).
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < m; ++i) {
        const Box3<S>& b = boxes_[i];
        if (b.empty()) continue;
        const S tol = grid_.tolerance;
        const std::size_t x0 = grid_.column_x(b.lo.x() - tol), x1 = grid_.column_x(b.hi.x() + tol);
        const std::size_t y0 = grid_.column_y(b.lo.y() - tol), y1 = grid_.column_y(b.hi.y() + tol);
        first_column_[i] = {static_cast<std::uint32_t>(x0), static_cast<std::uint32_t>(y0)};
        if ((x1 - x0 + 1) * (y1 - y0 + 1) > kMaxColumns) {
          if (pass == 0) large_.push_back(static_cast<std::uint32_t>(i));
          continue;
        }
        for (std::size_t x = x0; x <= x1; ++x)
          for (std::size_t y = y0; y <= y1; ++y) {
            const std::size_t c = grid_.index(x, y);
            if (pass == 0)
              ++start_[c + 1];
            else
              entries_[start_[c]++] = {b, static_cast<std::uint32_t>(i), first_column_[i].first,
                                       first_column_[i].second};
          }
      }
      if (pass == 0) {
        for (std::size_t c = 0; c < columns; ++c) start_[c + 1] += start_[c];
        entries_.resize(start_[columns]);
      }
    }
    for (std::size_t c = columns; c > 0; --c) start_[c] = start_[c - 1];  // undo the placing
    start_[0] = 0;
  }

  /// Calls visit(id) once for every box within distance `radius` of p (squared box distance <=
  /// radius^2), in an order fixed by the grid (callers that need index order sort the ids). A
  /// box listed in several of the columns read is reported from the first of them only.
  template <class Visit>
  void for_each_within(const Vec3<S>& p, S radius, Visit&& visit) const {
    if (boxes_.empty() || !(radius >= S(0))) return;
    const S r2 = radius * radius;
    for (std::uint32_t id : large_)
      if (boxes_[id].squared_distance(p) <= r2) visit(static_cast<std::size_t>(id));
    if (start_.size() < 2) return;
    const std::size_t x0 = grid_.column_x(p.x() - radius), x1 = grid_.column_x(p.x() + radius);
    const std::size_t y0 = grid_.column_y(p.y() - radius), y1 = grid_.column_y(p.y() + radius);
    for (std::size_t x = x0; x <= x1; ++x)
      for (std::size_t y = y0; y <= y1; ++y) {
        const std::size_t c = grid_.index(x, y);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          const Entry& en = entries_[k];
          // Reported from the first column both ranges share only: each box once per query.
          if (x != (en.x0 > x0 ? en.x0 : x0) || y != (en.y0 > y0 ? en.y0 : y0)) continue;
          if (en.box.squared_distance(p) <= r2) visit(static_cast<std::size_t>(en.id));
        }
      }
  }

  const Box3<S>& box(std::size_t id) const noexcept { return boxes_[id]; }
  /// Union of the listed boxes (empty when none).
  const Box3<S>& bounds() const noexcept { return bounds_; }

 private:
  std::vector<Box3<S>> boxes_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> first_column_;  ///< per box: (x, y)
  /// A box as listed in a column: its copy (read sequentially by queries: fetching boxes by id
  /// was a cache miss per entry, ~60% of a query), its id and its first column.
  struct Entry {
    Box3<S> box;
    std::uint32_t id = 0, x0 = 0, y0 = 0;
  };
  std::vector<std::uint32_t> start_, large_;
  std::vector<Entry> entries_;
  ColumnLayout<S> grid_;
  Box3<S> bounds_;
};

}  // namespace iapf
