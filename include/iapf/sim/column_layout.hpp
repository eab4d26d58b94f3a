// The column layout the two broadphase grids share (PointGrid for UAVs, BoxGrid for obstacle
// boxes): the horizontal plane over a bounding box cut into square columns, x-major. Columns are
// at least `cell` wide and coarser when the box is spread thin, so that at most `max_columns`
// exist (a dense array, never a wrong answer). Column coordinates are clamped to the grid, which
// keeps them monotone: a point inside a box lies in a column between the box corners' columns.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "iapf/box.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
struct ColumnLayout {
  Vec3<S> origin = Vec3<S>::Zero();  ///< the bounds' low corner (column (0, 0) starts there)
  S cell = S(1);                     ///< column side [m], >= the requested one
  S inv_cell = S(1);
  /// Rounding allowance of column boundaries: 64 ulps of the largest coordinate and the cell.
  S tolerance = S(0);
  std::size_t nx = 1, ny = 1;

  /// Columns of side >= `requested` (> 0; anything else means 1 m) over `bounds` (may be empty),
  /// doubled until nx * ny <= max_columns.
  void fit(const Box3<S>& bounds, S requested, double max_columns) noexcept {
    origin = bounds.empty() ? Vec3<S>::Zero() : bounds.lo;
    const S wx = bounds.empty() ? S(0) : bounds.hi.x() - bounds.lo.x();
    const S wy = bounds.empty() ? S(0) : bounds.hi.y() - bounds.lo.y();
    cell = requested > S(0) && std::isfinite(requested) ? requested : S(1);
    for (;;) {
      nx = along(wx);
      ny = along(wy);
      if (static_cast<double>(nx) * static_cast<double>(ny) <= max_columns) break;
      cell *= S(2);
    }
    inv_cell = S(1) / cell;
    tolerance = S(64) * std::numeric_limits<S>::epsilon() *
                ((bounds.empty() ? S(0) : bounds.magnitude()) + S(2) * cell);
  }

  std::size_t columns() const noexcept { return nx * ny; }
  std::size_t index(std::size_t x, std::size_t y) const noexcept { return x * ny + y; }
  std::size_t column_x(S x) const noexcept { return clamp((x - origin.x()) * inv_cell, nx); }
  std::size_t column_y(S y) const noexcept { return clamp((y - origin.y()) * inv_cell, ny); }

 private:
  std::size_t along(S width) const noexcept {
    const S c = std::floor(width / cell) + S(1);
    if (!(c >= S(1))) return 1;  // also NaN (an infinite width over an infinite cell)
    return c > S(1e9) ? std::size_t(1e9) : static_cast<std::size_t>(c);
  }
  static std::size_t clamp(S u, std::size_t count) noexcept {
    const S c = std::floor(u);
    if (!(c > S(0))) return 0;  // also NaN
    if (c >= static_cast<S>(count - 1)) return count - 1;
    return static_cast<std::size_t>(c);
  }
};

}  // namespace iapf
