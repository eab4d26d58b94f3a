// Swept-motion checks (issue 13, item 2). The run statistics sample the bodies at t = k dt; between
// two samples the integrator (dynamics.hpp: x1 = x0 + v1 dt) moves each UAV along the straight
// segment from x0 to x1, and each moving obstacle along its straight track (ObstacleTrack::at), so
// a body thinner than one step can be crossed with both samples outside it. These kernels give the
// closest approach over one step, exactly for UAV pairs and spheres, and to ~1e-12 of the step's
// length for cylinders and hemispheres. Pure, allocation-free.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "iapf/box.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/types.hpp"

namespace iapf {

/// The closest approach over one step: the smallest distance and where it is reached, as the
/// fraction s in [0, 1] of the step (t = t0 + s dt). `start`, `end`: the distances at s = 0, 1.
template <class S>
struct Approach {
  S distance = std::numeric_limits<S>::infinity();
  S fraction = S(0);
  S start = std::numeric_limits<S>::infinity();
  S end = std::numeric_limits<S>::infinity();
};

/// min over s in [0, 1] of ||d0 + s (d1 - d0)||: two UAVs moving at constant velocity over a step,
/// d0 and d1 their differences x_a - x_b at the step's two ends. Closed form (a quadratic in s).
template <class S>
Approach<S> closest_approach(const Vec3<S>& d0, const Vec3<S>& d1) noexcept {
  Approach<S> a;
  a.start = d0.norm();
  a.end = d1.norm();
  const Vec3<S> e = d1 - d0;
  const S ee = e.squaredNorm();
  S s = ee > S(0) ? -d0.dot(e) / ee : S(0);
  s = s > S(0) ? (s < S(1) ? s : S(1)) : S(0);  // NaN (non-finite d) -> 0
  const S d = (d0 + s * e).norm();
  // The end points exactly as the sampled checks compute them.
  a.distance = d;
  a.fraction = s;
  if (a.start <= a.distance) a = {a.start, S(0), a.start, a.end};
  if (a.end < a.distance) a = {a.end, S(1), a.start, a.end};
  return a;
}

namespace detail {

/// min over s in [s0, s1] of f(s) = signed distance from q0 + s (q1 - q0) to `o`'s surface. f is
/// convex (the signed distance to a convex body is convex, and every shape here is convex):
/// a coarse scan brackets the minimum even where rounding makes f slightly non-convex, then a
/// golden-section search narrows the bracket to 1e-13 of the segment.
template <class S>
void segment_minimum(const Obstacle<S>& o, const Vec3<S>& q0, const Vec3<S>& q1, S s0, S s1,
                     Approach<S>& best) noexcept {
  if (o.shape == ObstacleShape::sphere) {  // |centre - segment| - R, exactly
    const Approach<S> c = closest_approach(Vec3<S>(q0 - o.position), Vec3<S>(q1 - o.position));
    const S d = c.distance - o.radius;
    if (d < best.distance) {
      best.distance = d;
      best.fraction = s0 + (s1 - s0) * c.fraction;
    }
    return;
  }
  const auto f = [&](S s) {
    return closest_surface_point(o, Vec3<S>(q0 + s * (q1 - q0))).signed_distance;
  };
  const auto keep = [&](S s, S d) {
    if (d < best.distance) {
      best.distance = d;
      best.fraction = s;
    }
  };
  constexpr int kScan = 8;
  S fs[kScan + 1];
  int k_best = 0;
  for (int k = 0; k <= kScan; ++k) {
    fs[k] = f(S(k) / S(kScan));
    if (fs[k] < fs[k_best]) k_best = k;
  }
  S lo = S(k_best > 0 ? k_best - 1 : 0) / S(kScan);
  S hi = S(k_best < kScan ? k_best + 1 : kScan) / S(kScan);
  for (int k = 0; k <= kScan; ++k) keep(s0 + (s1 - s0) * S(k) / S(kScan), fs[k]);
  const S g = S(0.6180339887498949);
  S a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  S fa = f(a), fb = f(b);
  for (int it = 0; it < 64 && hi - lo > S(1e-13); ++it) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = f(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = f(b);
    }
  }
  keep(s0 + (s1 - s0) * a, fa);
  keep(s0 + (s1 - s0) * b, fb);
}

}  // namespace detail

/// The closest approach of a UAV flying straight from p0 (at t0) to p1 (at t1 = t0 + dt) to the
/// surface of `track` (signed distances: < 0 inside), the obstacle moving along its track over the
/// same interval. In the obstacle's frame at t1 the UAV's path is q(s) = p(s) - c(s) + c(t1): one
/// straight segment, or two when the obstacle reaches the end of its track during the step.
/// Empty when the path's box is farther than `within` [m] from the obstacle's box (a lower bound
/// of every distance on the path): the cheap cull for the many pairs that cannot touch.
template <class S>
std::optional<Approach<S>> swept_clearance(const ObstacleTrack<S>& track, S t0, S t1,
                                           const Vec3<S>& p0, const Vec3<S>& p1,
                                           S within) noexcept {
  const Obstacle<S> now = track.at(t1);
  Vec3<S> q0 = p0;
  Vec3<S> kink = p1;  // the path's corner (= p1 when the obstacle moves all step or not at all)
  S s_kink = S(1);
  if (track.moving) {
    const Vec3<S> c0 = track.at(t0).position;
    q0 = p0 - c0 + now.position;
    const S length = (track.end - track.body.position).norm();
    const S arrival = track.speed > S(0) ? length / track.speed : S(0);
    if (arrival > t0 && arrival < t1) {  // stops at s_kink: from there the UAV's own path
      s_kink = (arrival - t0) / (t1 - t0);
      kink = p0 + s_kink * (p1 - p0);
    }
  }
  Box3<S> path;
  path.extend(q0);
  path.extend(kink);
  path.extend(p1);
  const Box3<S> body = bounding_box(now);
  if (!(path.squared_distance(body) <= within * within)) return std::nullopt;
  Approach<S> a;
  a.start = closest_surface_point(now, q0).signed_distance;
  a.end = closest_surface_point(now, p1).signed_distance;
  detail::segment_minimum(now, q0, kink, S(0), s_kink, a);
  if (s_kink < S(1)) detail::segment_minimum(now, kink, p1, s_kink, S(1), a);
  return a;
}

}  // namespace iapf
