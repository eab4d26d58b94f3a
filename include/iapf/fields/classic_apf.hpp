// Traditional APF (Khatib), Eq. (6)-(10): the baseline A1 of §5.2.
//
// Lengths in the field's length unit. Vector forms of the paper's magnitudes:
//   F_ut = -alpha_ut (x - x_t)                                               (Eq. 7)
//   F_uo = beta_uo / d^2 (1/d - 1/d_o) n,  d = ||x - x_o|| <= d_o, else 0    (Eq. 9)
// where d is the distance to the obstacle surface and n the outward unit normal (the paper's
// ||x_u - x_o|| for a point obstacle; for extended obstacles the surface distance is the only
// reading under which the field keeps the UAV out of the obstacle).
#pragma once

#include "iapf/fields/field_result.hpp"

namespace iapf {

template <class S>
struct ClassicApfParams {
  S attractive_gain = S(1);      ///< alpha_ut of Eq. 6-7 (the paper gives no value)
  S repulsive_gain = S(1);       ///< beta_uo of Eq. 8-9 (the paper gives no value)
  S influence_distance = S(20);  ///< d_o of Eq. 8-9 [length unit]
};

/// U_ut = 0.5 alpha_ut ||x - x_t||^2, Eq. (6).
template <class S>
inline S classic_attractive_potential(const Vec3<S>& x, const Vec3<S>& target,
                                      const ClassicApfParams<S>& p) noexcept {
  return S(0.5) * p.attractive_gain * (x - target).squaredNorm();
}

/// F_ut = -alpha_ut (x - x_t), Eq. (7).
template <class S>
inline FieldForce<S> classic_attractive_force(const Vec3<S>& x, const Vec3<S>& target,
                                              const ClassicApfParams<S>& p,
                                              const FieldScales<S>& scales) noexcept {
  return detail::bounded(Vec3<S>(-p.attractive_gain * (x - target)), scales.force_limit);
}

/// U_uo = 0.5 beta_uo (1/d - 1/d_o)^2 for d <= d_o, else 0, Eq. (8); +infinity for d <= 0.
template <class S>
inline S classic_repulsive_potential(S d, const ClassicApfParams<S>& p) noexcept {
  if (d > p.influence_distance) return S(0);
  if (d <= S(0)) return std::numeric_limits<S>::infinity();
  const S k = S(1) / d - S(1) / p.influence_distance;
  return S(0.5) * p.repulsive_gain * k * k;
}

/// F_uo of Eq. (9) at surface distance `d` with outward unit normal `normal`. Inside the obstacle
/// (d <= 0, where U is +infinity) the result is a barrier.
template <class S>
inline FieldForce<S> classic_repulsive_force(S d, const Vec3<S>& normal,
                                             const ClassicApfParams<S>& p,
                                             const FieldScales<S>& scales) noexcept {
  if (!(d <= p.influence_distance)) return {};
  if (d <= detail::tiny_length<S>()) return detail::barrier(normal);
  const S magnitude = p.repulsive_gain / (d * d) * (S(1) / d - S(1) / p.influence_distance);
  return detail::bounded(Vec3<S>(magnitude * normal), scales.force_limit);
}

}  // namespace iapf
