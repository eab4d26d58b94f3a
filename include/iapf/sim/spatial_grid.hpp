// Column grid of points: the UAV broadphase. Rebuilt from scratch every step in O(n log k) (no
// tree to rebalance when everything moves), queried by box in O(columns log k + hits).
//
// The horizontal plane is cut into square columns of side `cell` over the points' bounding box
// (a dense array: at most ~4 n columns, coarser when the points are spread thin); within a
// column the points are sorted by z. A query visits the columns that reach the query region and,
// in each, only the run of points inside the region's z range. It replaced a hashed 3D grid, whose
// cost was its cell lookups per query (docs/performance.md, "Design measurements").
// Non-finite points are not stored (they are at no finite distance from anything).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "iapf/box.hpp"
#include "iapf/sim/column_layout.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
class PointGrid {
 public:
  /// Sizes every buffer for up to n points: build() with n or fewer points allocates nothing.
  void reserve(std::size_t n) {
    capacity_ = n;
    max_columns_ = 4 * n + 16;
    start_.reserve(max_columns_ + 1);
    points_.reserve(n);
    z_.reserve(n);
    index_.reserve(n);
    order_.reserve(n);
    column_.reserve(n);
  }

  /// Stores points position(0) .. position(n - 1) in columns of side `cell` (> 0). Allocates only
  /// when n exceeds what reserve() prepared.
  template <class PositionOf>
  void build(std::size_t n, PositionOf&& position, S cell) {
    if (n > capacity_ || start_.capacity() == 0) reserve(n);
    bounds_ = Box3<S>();
    stored_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<S>& p = position(i);
      if (!detail::all_finite(p)) continue;
      bounds_.extend(p);
      ++stored_;
    }
    // Columns of side >= cell, few enough for the reserved array: a spread-out swarm gets
    // coarser columns, never a wrong answer.
    grid_.fit(bounds_, cell, static_cast<double>(max_columns_));
    const std::size_t columns = grid_.columns();

    // Counting sort by column (stable: index order within a column), then z order per column.
    start_.assign(columns + 1, 0);
    column_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<S>& p = position(i);
      if (!detail::all_finite(p)) {
        column_[i] = kNone;
        continue;
      }
      const std::uint32_t c =
          static_cast<std::uint32_t>(grid_.index(grid_.column_x(p.x()), grid_.column_y(p.y())));
      column_[i] = c;
      ++start_[c + 1];
    }
    for (std::size_t c = 0; c < columns; ++c) start_[c + 1] += start_[c];
    points_.resize(stored_);
    z_.resize(stored_);
    index_.resize(stored_);
    for (std::size_t i = 0; i < n; ++i) {  // start_[c] runs up to the end of column c here...
      if (column_[i] == kNone) continue;
      index_[start_[column_[i]]++] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t c = columns; c > 0; --c) start_[c] = start_[c - 1];  // ...and back
    start_[0] = 0;
    for (std::size_t c = 0; c < columns; ++c) {
      const auto b = index_.begin() + start_[c], e = index_.begin() + start_[c + 1];
      std::sort(b, e, [&](std::uint32_t a, std::uint32_t d) {
        const S za = position(a).z(), zd = position(d).z();
        return za < zd || (za == zd && a < d);
      });
    }
    for (std::size_t s = 0; s < stored_; ++s) {
      points_[s] = position(index_[s]);
      z_[s] = points_[s].z();
    }
    order_.assign(index_.begin(), index_.end());
    for (std::size_t i = 0; i < n; ++i)
      if (column_[i] == kNone) order_.push_back(static_cast<std::uint32_t>(i));
  }

  /// Every point index 0 .. n - 1 once, in storage order (column by column, z within a column),
  /// the non-finite ones last: visiting points in this order keeps neighbouring queries on
  /// neighbouring memory.
  const std::vector<std::uint32_t>& order() const noexcept { return order_; }

  /// Calls visit(index, position) once for every stored point inside `box` (possibly also for a
  /// few just outside it: callers test the exact distance).
  template <class Visit>
  void for_each_in_box(const Box3<S>& box, Visit&& visit) const {
    for_each_near(box, S(0), visit);
  }

  /// Calls visit(index, position) once for every stored point within distance r of `target`
  /// (a box; a point is a box with lo = hi), and possibly for some farther ones (those in the
  /// columns and z range that reach the region). Callers test the exact distance.
  template <class Visit>
  void for_each_near(const Box3<S>& target, S r, Visit&& visit) const {
    if (stored_ == 0 || target.empty() || !(r >= S(0))) return;
    const Box3<S> box = target.inflated(r);
    if (!(box.lo.array() <= bounds_.hi.array()).all() ||
        !(bounds_.lo.array() <= box.hi.array()).all())
      return;  // disjoint from every stored point
    const std::size_t x0 = grid_.column_x(box.lo.x()), x1 = grid_.column_x(box.hi.x());
    const std::size_t y0 = grid_.column_y(box.lo.y()), y1 = grid_.column_y(box.hi.y());
    const double columns = static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1);
    // A column costs about as much as a few point tests: with few points, scan them all.
    if (S(4) * static_cast<S>(columns) > static_cast<S>(stored_)) {
      for (std::size_t s = 0; s < stored_; ++s)
        if (target.squared_distance(points_[s]) <= r * r)
          visit(static_cast<std::size_t>(index_[s]), points_[s]);
      return;
    }
    // Gap between the target and column c along x or y (0 when they overlap). The column spans
    // [origin + c cell, origin + (c + 1) cell) up to the rounding of column_x/y(), which the
    // tolerance covers: a column is skipped only when none of its points can be within r.
    const auto gap = [&](std::size_t c, int a) {
      const S c_lo = grid_.origin[a] + static_cast<S>(c) * grid_.cell - grid_.tolerance;
      const S c_hi = c_lo + grid_.cell + S(2) * grid_.tolerance;
      return c_hi < target.lo[a] ? target.lo[a] - c_hi
                                 : (c_lo > target.hi[a] ? c_lo - target.hi[a] : S(0));
    };
    const S r2 = r * r;
    const S z_lo = box.lo.z(), z_hi = box.hi.z();
    for (std::size_t x = x0; x <= x1; ++x) {
      const S gx = gap(x, 0);
      for (std::size_t y = y0; y <= y1; ++y) {
        const S gy = gap(y, 1);
        if (gx * gx + gy * gy > r2) continue;
        const std::size_t c = grid_.index(x, y);
        const auto b = z_.begin() + start_[c], e = z_.begin() + start_[c + 1];
        // Short columns: a linear scan beats a binary search's mispredictions; long ones: not.
        auto it = b;
        if (e - b > 24)
          it = std::lower_bound(b, e, z_lo);
        else
          while (it != e && *it < z_lo) ++it;
        for (; it != e && *it <= z_hi; ++it) {
          const std::size_t s = static_cast<std::size_t>(it - z_.begin());
          visit(static_cast<std::size_t>(index_[s]), points_[s]);
        }
      }
    }
  }

  /// Bounding box of the stored points (empty when none).
  const Box3<S>& bounds() const noexcept { return bounds_; }
  std::size_t size() const noexcept { return stored_; }
  /// Side of the columns actually used (>= the requested cell).
  S cell() const noexcept { return grid_.cell; }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  std::vector<std::uint32_t> start_;  ///< per column: first entry; size columns + 1
  std::vector<Vec3<S>> points_;       ///< positions in (column, z, index) order
  std::vector<S> z_;                  ///< their z, contiguous for the binary searches
  std::vector<std::uint32_t> index_, order_;
  std::vector<std::uint32_t> column_;  ///< per input point (build scratch)
  std::size_t stored_ = 0, capacity_ = 0, max_columns_ = 16;
  ColumnLayout<S> grid_;
  Box3<S> bounds_;
};

}  // namespace iapf
