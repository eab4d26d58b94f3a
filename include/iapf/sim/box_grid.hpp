// Column grid of boxes: the obstacle broadphase. Obstacles stand on the ground or float at any
// height, and a tall cylinder's box spans every altitude, which ruins the culling of a
// bounding-volume tree (measured on the benchmark world of 10 000 obstacles, a third of them
// full-height cylinders: 2.0 us per range query for 3.5 hits). Here each box is listed in every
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
    origin_ = all.empty() ? Vec3<S>::Zero() : all.lo;
    const S wx = all.empty() ? S(0) : all.hi.x() - all.lo.x();
    const S wy = all.empty() ? S(0) : all.hi.y() - all.lo.y();
    cell_ = cell > S(0) && std::isfinite(cell) ? cell : S(1);
    const double max_columns = 4.0 * static_cast<double>(present) + 16.0;
    for (;;) {
      nx_ = along(wx);
      ny_ = along(wy);
      if (static_cast<double>(nx_) * static_cast<double>(ny_) <= max_columns) break;
      cell_ *= S(2);
    }
    inv_cell_ = S(1) / cell_;
    tolerance_ = S(64) * std::numeric_limits<S>::epsilon() *
                 ((all.empty() ? S(0) : all.magnitude()) + S(2) * cell_);
    const std::size_t columns = nx_ * ny_;
    start_.assign(columns + 1, 0);
    // Two passes: count, then place (ids ascending within each column).
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = 0; i < m; ++i) {
        const Box3<S>& b = boxes_[i];
        if (b.empty()) continue;
        const std::size_t x0 = column(b.lo.x() - tolerance_, origin_.x(), nx_),
                          x1 = column(b.hi.x() + tolerance_, origin_.x(), nx_);
        const std::size_t y0 = column(b.lo.y() - tolerance_, origin_.y(), ny_),
                          y1 = column(b.hi.y() + tolerance_, origin_.y(), ny_);
        first_column_[i] = {static_cast<std::uint32_t>(x0), static_cast<std::uint32_t>(y0)};
        if ((x1 - x0 + 1) * (y1 - y0 + 1) > kMaxColumns) {
          if (pass == 0) large_.push_back(static_cast<std::uint32_t>(i));
          continue;
        }
        for (std::size_t x = x0; x <= x1; ++x)
          for (std::size_t y = y0; y <= y1; ++y) {
            const std::size_t c = x * ny_ + y;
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
    const std::size_t x0 = column(p.x() - radius, origin_.x(), nx_),
                      x1 = column(p.x() + radius, origin_.x(), nx_);
    const std::size_t y0 = column(p.y() - radius, origin_.y(), ny_),
                      y1 = column(p.y() + radius, origin_.y(), ny_);
    for (std::size_t x = x0; x <= x1; ++x)
      for (std::size_t y = y0; y <= y1; ++y) {
        const std::size_t c = x * ny_ + y;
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
  std::size_t along(S width) const noexcept {
    const S c = std::floor(width / cell_) + S(1);
    if (!(c >= S(1))) return 1;
    return c > S(1e9) ? std::size_t(1e9) : static_cast<std::size_t>(c);
  }
  /// Column of coordinate v, clamped to the grid (monotone: a box's columns lie between its
  /// corners' columns, and a query's between its bounds').
  std::size_t column(S v, S origin, std::size_t count) const noexcept {
    const S c = std::floor((v - origin) * inv_cell_);
    if (!(c > S(0))) return 0;
    if (c >= static_cast<S>(count - 1)) return count - 1;
    return static_cast<std::size_t>(c);
  }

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
  std::size_t nx_ = 1, ny_ = 1;
  Box3<S> bounds_;
  Vec3<S> origin_ = Vec3<S>::Zero();
  S cell_ = S(1), inv_cell_ = S(1), tolerance_ = S(0);
};

}  // namespace iapf
