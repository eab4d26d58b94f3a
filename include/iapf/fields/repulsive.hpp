// Improved repulsive field of an obstacle, Eq. (16)-(20): planning angle theta, coordination gain
// beta(theta, v_o, rho), influence factor ||x - x_t||^q and the (d_omin, d_omax] action region.
//
// Lengths in the field's length unit. With d = ||x - x_op||, r = ||x - x_t||, n_o the outward unit
// vector from the surface point x_op to the UAV and n_t = (x - x_t)/r, the gradient of Eq. 16 at
// fixed beta (as the paper differentiates) is, as a vector,
//   F = beta [ (1/d - 1/d_omax) r^q / d^2  n_o  -  0.5 q (1/d - 1/d_omax)^2 r^(q-1)  n_t ]  (Eq.
//   17)
// The paper writes the two terms as scalars; the second one points towards the target, which is
// what lets it "reduce the repulsive force" near the goal (§3.2.2). When x_op is the closest
// surface point, grad d = n_o exactly, so Eq. 17 is the true gradient of Eq. 16 (tested).
#pragma once

#include "iapf/fields/field_result.hpp"

namespace iapf {

template <class S>
struct RepulsiveParams {
  S d_min = S(2);   ///< d_omin of Eq. 16-19: inside it the potential is +infinity [length unit]
  S d_max = S(20);  ///< d_omax of Eq. 16-17: influence distance [length unit]
  S q = S(0.5);     ///< exponent of the influence factor ||x - x_t||^q, q in (0, 1)
  /// Include the obstacle speed v_o in the gain (Eq. 18, first branch). Off for the baseline A3,
  /// whose repulsion "does not consider dynamic obstacles" (§5.2).
  bool use_obstacle_speed = true;
};

/// Planning angle theta_ui of Eq. (20): the angle at the UAV between the directions to the target
/// and to the obstacle's geometric centre x_o. Evaluated as atan2(|a x b|, a . b), which equals the
/// paper's arccos of the law of cosines but stays accurate near 0 and pi. Degenerate (UAV at the
/// target or at x_o): 0, so that beta falls back to 1 + 0 = 1.
template <class S>
inline S planning_angle(const Vec3<S>& x, const Vec3<S>& target,
                        const Vec3<S>& obstacle_centre) noexcept {
  const Vec3<S> a = target - x;
  const Vec3<S> b = obstacle_centre - x;
  const S tiny = detail::tiny_length<S>();
  if (a.norm() <= tiny || b.norm() <= tiny) return S(0);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// rho_uopi = ||x - x_op|| - d_omin, Eq. (19).
template <class S>
inline S repulsive_rho(S d, const RepulsiveParams<S>& p) noexcept {
  return d - p.d_min;
}

/// beta_uo(theta, v_o, rho) of Eq. (18). `v_o` is the obstacle speed already divided by the
/// velocity unit. The first branch applies for theta > 0, v_o > 0 inside (d_omin, d_omax].
template <class S>
inline S repulsive_gain(S theta, S v_o, S d, const RepulsiveParams<S>& p, S exponent_cap) noexcept {
  const S rho = repulsive_rho(d, p);
  const bool in_region = d > p.d_min && d <= p.d_max;
  const bool moving = p.use_obstacle_speed && theta > S(0) && v_o > S(0) && in_region;
  return S(1) + theta * detail::capped_exp(moving ? v_o - rho : -rho, exponent_cap);
}

/// U_uopi of Eq. (16) at surface distance d and target distance r, with the gain `beta` given.
/// +infinity for d <= d_omin, 0 beyond d_omax.
template <class S>
inline S repulsive_potential(S d, S r, S beta, const RepulsiveParams<S>& p) noexcept {
  if (d > p.d_max) return S(0);
  if (d <= p.d_min) return std::numeric_limits<S>::infinity();
  const S k = S(1) / d - S(1) / p.d_max;
  return S(0.5) * beta * k * k * std::pow(r, p.q);
}

/// Geometry of one obstacle as seen from the UAV: what Eq. 16-20 need.
template <class S>
struct ObstacleView {
  Vec3<S> surface_point = Vec3<S>::Zero();  ///< x_op [length unit]
  Vec3<S> normal = Vec3<S>::UnitZ();        ///< outward unit normal at x_op
  S distance = S(0);  ///< signed ||x - x_op||: negative inside the obstacle [length unit]
  Vec3<S> centre = Vec3<S>::Zero();  ///< geometric centre x_o of Eq. 20 [length unit]
  S speed = S(0);                    ///< v_o of Eq. 18 [velocity unit]
};

/// F_uopi of Eq. (17) with the gain of Eq. (18)-(20). In [0, d_omin] the potential is +infinity
/// and the result is a barrier along the outward normal.
template <class S>
inline FieldForce<S> repulsive_force(const Vec3<S>& x, const Vec3<S>& target,
                                     const ObstacleView<S>& o, const RepulsiveParams<S>& p,
                                     const FieldScales<S>& scales) noexcept {
  const S d = o.distance;
  if (!(d <= p.d_max)) return {};  // also rejects NaN
  if (d <= p.d_min) return detail::barrier(o.normal);
  const Vec3<S> to_target = x - target;
  const S r = to_target.norm();
  const S theta = planning_angle(x, target, o.centre);
  const S beta = repulsive_gain(theta, o.speed, d, p, scales.exponent_cap);
  const S k = S(1) / d - S(1) / p.d_max;
  // r^(q-1) diverges at the target for q < 1; below tiny_length the target direction n_t is
  // undefined and the second term is dropped (its direction is zero).
  const S r_safe = r > detail::tiny_length<S>() ? r : detail::tiny_length<S>();
  const Vec3<S> n_t = detail::unit_or_zero(to_target, r);
  // grad ||x - x_op|| at fixed x_op: the surface normal for the closest point, the centre-line
  // direction for the paper's literal intersection point.
  Vec3<S> n_o = detail::unit_or_zero(Vec3<S>(x - o.surface_point));
  if (n_o.isZero()) n_o = o.normal;
  const Vec3<S> f = beta * (k * std::pow(r, p.q) / (d * d) * n_o -
                            S(0.5) * p.q * k * k * std::pow(r_safe, p.q - S(1)) * n_t);
  return detail::bounded(f, scales.force_limit);
}

}  // namespace iapf
