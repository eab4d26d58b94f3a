// Hashed uniform grid of points: the UAV broadphase. Rebuilt from scratch every step in O(n) by a
// counting sort (no tree to rebalance when everything moves), queried by box in O(cells + hits).
//
// Cells are cubes of side `cell` anchored at the points' bounding box; a cell (ix, iy, iz) lives
// in bucket hash(ix, iy, iz) of a power-of-two table with >= 2 n buckets, so empty space costs no
// memory however sparse the swarm. Every stored entry keeps its cell key, so a query visits a cell
// only through the entries that really belong to it: no duplicates even when two cells share a
// bucket. A query box that spans more cells than there are buckets is answered by a scan of all
// entries instead (also when the points are so few that a scan is cheaper). Non-finite points are
// not stored (they are at no finite distance from
// anything).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "iapf/box.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
class PointGrid {
 public:
  /// Sizes every buffer for up to n points: build() with n or fewer points allocates nothing.
  void reserve(std::size_t n) {
    capacity_ = n;
    std::size_t b = 16;
    while (b < 2 * n) b *= 2;
    start_.assign(b + 1, 0);
    count_.assign(b, 0);
    points_.reserve(n);
    index_.reserve(n);
    key_.reserve(n);
    scratch_key_.reserve(n);
    scratch_bucket_.reserve(n);
  }

  /// Stores points position(0) .. position(n - 1) in cells of side `cell` (> 0). Allocates only
  /// when n exceeds what reserve() prepared.
  template <class PositionOf>
  void build(std::size_t n, PositionOf&& position, S cell) {
    if (n > capacity_ || count_.empty()) reserve(n);
    const std::size_t buckets = count_.size();
    mask_ = static_cast<std::uint64_t>(buckets - 1);
    bits_ = 0;
    while ((std::size_t(1) << bits_) < buckets) ++bits_;

    bounds_ = Box3<S>();
    stored_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<S>& p = position(i);
      if (!detail::all_finite(p)) continue;
      bounds_.extend(p);
      ++stored_;
    }
    // At most 2^20 cells per axis, so that a cell key packs into 63 bits and converting a
    // coordinate to an integer cannot overflow: a huge spread gets coarser cells, never wrong
    // answers.
    const S spread = bounds_.empty() ? S(0) : (bounds_.hi - bounds_.lo).maxCoeff();
    const S coarsest = spread / S(kAxisCells - 2);
    cell_ = cell > coarsest ? cell : coarsest;
    if (!(cell_ > S(0))) cell_ = S(1);
    inv_cell_ = S(1) / cell_;
    origin_ = bounds_.empty() ? Vec3<S>::Zero() : bounds_.lo;
    tolerance_ = S(64) * std::numeric_limits<S>::epsilon() *
                 ((bounds_.empty() ? S(0) : bounds_.magnitude()) + S(2) * cell_);

    std::fill(count_.begin(), count_.end(), 0u);
    scratch_key_.resize(n);
    scratch_bucket_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3<S>& p = position(i);
      if (!detail::all_finite(p)) {
        scratch_bucket_[i] = kNone;
        continue;
      }
      const std::uint64_t k = key(cell_of(p.x(), 0), cell_of(p.y(), 1), cell_of(p.z(), 2));
      const std::uint32_t b = bucket(k);
      scratch_key_[i] = k;
      scratch_bucket_[i] = b;
      ++count_[b];
    }
    start_[0] = 0;
    for (std::size_t b = 0; b < buckets; ++b) start_[b + 1] = start_[b] + count_[b];
    points_.resize(stored_);
    index_.resize(stored_);
    key_.resize(stored_);
    // Stable counting sort: within a bucket, entries keep increasing point index.
    for (std::size_t b = 0; b < buckets; ++b) count_[b] = start_[b];
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t b = scratch_bucket_[i];
      if (b == kNone) continue;
      const std::uint32_t slot = count_[b]++;
      points_[slot] = position(i);
      index_[slot] = static_cast<std::uint32_t>(i);
      key_[slot] = scratch_key_[i];
    }
  }

  /// Calls visit(index, position) once for every stored point inside `box` (possibly also for a
  /// few just outside it: callers test the exact distance).
  template <class Visit>
  void for_each_in_box(const Box3<S>& box, Visit&& visit) const {
    for_each_near(box, S(0), visit);
  }

  /// Calls visit(index, position) once for every stored point within distance r of `target`
  /// (a box; a point is a box with lo = hi), and possibly for some farther ones: whole cells are
  /// visited, and only the cells entirely farther than r are skipped. Callers test the exact
  /// distance.
  template <class Visit>
  void for_each_near(const Box3<S>& target, S r, Visit&& visit) const {
    if (stored_ == 0 || target.empty() || !(r >= S(0))) return;
    const Box3<S> box = target.inflated(r);
    if (!(box.lo.array() <= bounds_.hi.array()).all() ||
        !(bounds_.lo.array() <= box.hi.array()).all())
      return;  // disjoint from every stored point
    std::int64_t lo[3], hi[3];
    double cells = 1;
    for (int a = 0; a < 3; ++a) {
      lo[a] = cell_of(box.lo[a], a);
      hi[a] = cell_of(box.hi[a], a);
      cells *= static_cast<double>(hi[a] - lo[a] + 1);
    }
    // A cell lookup (hash, bucket scan, likely cache miss) costs about four point tests: with
    // fewer points than that, looking at every point is cheaper.
    if (S(4) * static_cast<S>(cells) > static_cast<S>(stored_)) {
      for (std::size_t s = 0; s < stored_; ++s)
        if (target.squared_distance(points_[s]) <= r * r)
          visit(static_cast<std::size_t>(index_[s]), points_[s]);
      return;
    }
    // Gap between the target and cell c along axis a, in metres (0 when they overlap). The cell
    // spans [origin + c cell, origin + (c + 1) cell) up to the rounding of cell_of(), which the
    // tolerance covers: a cell is skipped only when no point assigned to it can be within r.
    const auto gap = [&](std::int64_t c, int a) {
      const S c_lo = origin_[a] + static_cast<S>(c) * cell_ - tolerance_;
      const S c_hi = c_lo + cell_ + S(2) * tolerance_;
      return c_hi < target.lo[a] ? target.lo[a] - c_hi
                                 : (c_lo > target.hi[a] ? c_lo - target.hi[a] : S(0));
    };
    const S r2 = r * r;
    for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
      const S gx = gap(x, 0);
      const S gx2 = gx * gx;
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        const S gy = gap(y, 1);
        const S gxy2 = gx2 + gy * gy;
        if (gxy2 > r2) continue;
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
          const S gz = gap(z, 2);
          if (gxy2 + gz * gz > r2) continue;
          const std::uint64_t k = key(x, y, z);
          const std::uint32_t b = bucket(k);
          for (std::uint32_t s = start_[b]; s < start_[b + 1]; ++s)
            if (key_[s] == k) visit(static_cast<std::size_t>(index_[s]), points_[s]);
        }
      }
    }
  }

  /// Bounding box of the stored points (empty when none).
  const Box3<S>& bounds() const noexcept { return bounds_; }
  std::size_t size() const noexcept { return stored_; }
  S cell() const noexcept { return cell_; }

 private:
  static constexpr std::int64_t kAxisCells = std::int64_t(1) << 20;
  static constexpr std::uint32_t kNone = 0xffffffffu;

  static bool inside(const Vec3<S>& p, const Box3<S>& b) noexcept {
    return (b.lo.array() <= p.array()).all() && (p.array() <= b.hi.array()).all();
  }
  /// Cell coordinate along axis a, clamped to [0, 2^20): monotone in x, so a point inside a box
  /// is in a cell between the cells of the box corners.
  std::int64_t cell_of(S x, int a) const noexcept {
    const S c = std::floor((x - origin_[a]) * inv_cell_);
    if (!(c > S(0))) return 0;  // also NaN
    if (c >= S(kAxisCells - 1)) return kAxisCells - 1;
    return static_cast<std::int64_t>(c);
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) noexcept {
    return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 21) |
           (static_cast<std::uint64_t>(z) << 42);
  }
  std::uint32_t bucket(std::uint64_t k) const noexcept {
    // Fibonacci hashing: the high bits of k * 2^64 / phi spread neighbouring cells apart.
    const std::uint64_t h = k * 0x9E3779B97F4A7C15ull;
    return static_cast<std::uint32_t>(bits_ == 0 ? 0 : (h >> (64 - bits_)) & mask_);
  }

  std::vector<std::uint32_t> start_, count_;
  std::vector<Vec3<S>> points_;  ///< positions in bucket order (cache-friendly queries)
  std::vector<std::uint32_t> index_;
  std::vector<std::uint64_t> key_;
  std::vector<std::uint64_t> scratch_key_;
  std::vector<std::uint32_t> scratch_bucket_;
  std::size_t stored_ = 0, capacity_ = 0;
  std::uint64_t mask_ = 0;
  unsigned bits_ = 0;
  Box3<S> bounds_;
  Vec3<S> origin_ = Vec3<S>::Zero();
  S cell_ = S(1), inv_cell_ = S(1), tolerance_ = S(0);
};

}  // namespace iapf
