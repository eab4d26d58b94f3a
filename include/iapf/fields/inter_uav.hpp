// Potential field between UAVs weighted by the communication weight a_ij, Eq. (21)-(24).
//
// Lengths in the field's length unit. For one pair at distance d = ||x_i - x_j|| with unit vector
// e = (x_i - x_j)/d, rho = |d - d_uij| and gains alpha = 1 + e^rho, beta = 1 + e^-rho (Eq. 23-24),
// the vector forms of Eq. 22 (gradients of Eq. 21 at fixed gains) are
//   d in (d_uij, d_umax]:  literal   F = -a alpha (x_i - x_j)           (Eq. 22, first line)
//                          deviation F = -a alpha (d - d_uij) e         (see InterUavAttraction)
//   d in [d_umin, d_uij):  F = a beta / d^2 (1/d - 1/d_uij) e           (Eq. 22, second line)
//   otherwise:             0 (literal), or a barrier below d_umin (see InnerRegion)
#pragma once

#include "iapf/fields/field_result.hpp"

namespace iapf {

/// Eq. 22's attractive branch is the gradient of 0.5 a alpha ||x_i - x_j||^2: it pulls the pair
/// together and does not vanish at d = d_uij, although §3.2.3 says the force is zero there.
enum class InterUavAttraction {
  literal,   ///< Eq. 21-22 as printed: U = 0.5 a alpha ||x_i - x_j||^2
  deviation  ///< U = 0.5 a alpha (d - d_uij)^2: zero at d_uij, as the text says it should be
};

/// Eq. 21 sets the field to 0 for d < d_umin, so two UAVs closer than d_umin do not repel at all;
/// the collision argument of Eq. 41 instead needs U -> infinity at collision.
enum class InnerRegion {
  zero,    ///< Eq. 21 as printed: no force below d_umin
  barrier  ///< +infinity below d_umin, treated like Eq. 16-17 inside d_omin
};

template <class S>
struct InterUavParams {
  S d_min = S(2);    ///< d_umin of Eq. 21-22 [length unit]
  S d_max = S(100);  ///< d_umax of Eq. 21-22: beyond it the field is zero [length unit]
  InterUavAttraction attraction = InterUavAttraction::literal;
  InnerRegion inner_region = InnerRegion::zero;
};

/// rho_uij = | ||x_i - x_j|| - d_uij |, Eq. (24).
template <class S>
inline S inter_uav_rho(S d, S expected_distance) noexcept {
  return std::abs(d - expected_distance);
}

/// Mutual reference gain alpha_uij = 1 + e^{rho}, Eq. (23).
template <class S>
inline S inter_uav_attraction_gain(S rho, S exponent_cap) noexcept {
  return S(1) + detail::capped_exp(rho, exponent_cap);
}

/// Mutual exclusion gain beta_uij = 1 + e^{-rho}, Eq. (23).
template <class S>
inline S inter_uav_repulsion_gain(S rho, S exponent_cap) noexcept {
  return S(1) + detail::capped_exp(-rho, exponent_cap);
}

/// One pair's term of U_uij, Eq. (21), at distance d with weight a_ij and the branch's gain
/// (alpha or beta, held fixed) given. +infinity below d_umin when the inner region is a barrier.
template <class S>
inline S inter_uav_potential(S d, S weight, S expected_distance, S gain,
                             const InterUavParams<S>& p) noexcept {
  if (d > p.d_max) return S(0);
  if (d < p.d_min) {
    return p.inner_region == InnerRegion::barrier ? std::numeric_limits<S>::infinity() : S(0);
  }
  if (d > expected_distance) {
    const S m = p.attraction == InterUavAttraction::literal ? d : d - expected_distance;
    return S(0.5) * weight * gain * m * m;
  }
  if (d < expected_distance) {
    const S k = S(1) / d - S(1) / expected_distance;
    return S(0.5) * weight * gain * k * k;
  }
  return S(0);
}

/// One pair's term of F_uij, Eq. (22)-(24): the force on UAV i from UAV j.
template <class S>
inline FieldForce<S> inter_uav_force(const Vec3<S>& xi, const Vec3<S>& xj, S weight,
                                     S expected_distance, const InterUavParams<S>& p,
                                     const FieldScales<S>& scales) noexcept {
  const Vec3<S> diff = xi - xj;
  const S d = diff.norm();
  if (!(d <= p.d_max)) return {};
  if (d < p.d_min) {
    if (p.inner_region == InnerRegion::barrier) return detail::barrier(diff);
    return {};
  }
  const S rho = inter_uav_rho(d, expected_distance);
  const Vec3<S> e = detail::unit_or_zero(diff, d);
  Vec3<S> f = Vec3<S>::Zero();
  if (d > expected_distance) {
    const S alpha = inter_uav_attraction_gain(rho, scales.exponent_cap);
    f = p.attraction == InterUavAttraction::literal
            ? Vec3<S>(-weight * alpha * diff)
            : Vec3<S>(-weight * alpha * (d - expected_distance) * e);
  } else if (d < expected_distance && d > detail::tiny_length<S>()) {
    const S beta = inter_uav_repulsion_gain(rho, scales.exponent_cap);
    f = weight * beta / (d * d) * (S(1) / d - S(1) / expected_distance) * e;
  }
  return detail::bounded(f, scales.force_limit);
}

}  // namespace iapf
