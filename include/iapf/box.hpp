// Axis-aligned boxes: the bounding volumes of the broadphase (sim/spatial_grid.hpp, sim/box_grid.hpp) and the obstacles' bounding_box().
#pragma once

#include <cmath>
#include <limits>

#include "iapf/types.hpp"

namespace iapf {

/// Axis-aligned box [lo, hi] in metres. Empty when any lo > hi (the default).
template <class S>
struct Box3 {
  Vec3<S> lo = Vec3<S>::Constant(std::numeric_limits<S>::infinity());
  Vec3<S> hi = Vec3<S>::Constant(-std::numeric_limits<S>::infinity());

  static Box3 around(const Vec3<S>& p, S r) noexcept {
    return {p - Vec3<S>::Constant(r), p + Vec3<S>::Constant(r)};
  }
  bool empty() const noexcept { return !(lo.array() <= hi.array()).all(); }
  void extend(const Vec3<S>& p) noexcept {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Box3& b) noexcept {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Box3 inflated(S r) const noexcept {
    return {lo - Vec3<S>::Constant(r), hi + Vec3<S>::Constant(r)};
  }
  Vec3<S> centre() const noexcept { return S(0.5) * (lo + hi); }
  bool contains(const Box3& b) const noexcept {
    return (lo.array() <= b.lo.array()).all() && (b.hi.array() <= hi.array()).all();
  }
  /// Squared Euclidean distance from p to the box (0 inside). A lower bound of the distance from p
  /// to anything the box bounds. NaN for a NaN p (which is then culled by every query).
  // Always inlined: the broadphase loops call it once per candidate, and GCC 12 -O3 kept it out
  // of line in the per-obstacle nearest-UAV search (docs/performance.md, session 9).
  EIGEN_ALWAYS_INLINE S squared_distance(const Vec3<S>& p) const noexcept {
    // The max form: the comparisons of a broadphase query are unpredictable and mispredictions
    // dominated the branchy form (docs/performance.md). GCC 12 -O3 (x86-64, SSE2) makes maxpd of
    // the first two lanes in double and still branches on the third, and on all three in float.
    // At most one of the two terms is non-zero.
    const Vec3<S> e = (lo - p).cwiseMax(S(0)) + (p - hi).cwiseMax(S(0));
    return e.squaredNorm();
  }
  /// Squared Euclidean distance between the two boxes (0 when they overlap): a lower bound of the
  /// distance between anything they bound.
  S squared_distance(const Box3& b) const noexcept {
    const Vec3<S> e = (lo - b.hi).cwiseMax(S(0)) + (b.lo - hi).cwiseMax(S(0));
    return e.squaredNorm();
  }
  /// Largest |coordinate| of the box: the scale of its rounding errors.
  S magnitude() const noexcept { return lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).maxCoeff(); }
};

namespace detail {

/// Slack added to every broadphase query radius so that culling is conservative whatever the
/// rounding of the exact distance computed afterwards: 1e-6 of the radius plus 1024 ulps of the
/// coordinates. Culling only ever drops bodies the exact test would reject; a slightly larger
/// candidate set costs a few comparisons and changes no result.
template <class S>
inline S query_slack(S radius, S magnitude) noexcept {
  const S eps = std::numeric_limits<S>::epsilon();
  return S(1e-6) * radius + S(1024) * eps * (S(1) + magnitude + radius);
}

}  // namespace detail
}  // namespace iapf
