// Improved attractive field of the target with self-adjusting coordination gains, Eq. (12)-(15).
//
// All lengths are in the field's length unit (FieldScales::length_unit): the controller divides
// positions by it before calling. As in the paper, the gains alpha_ut1/2(rho) are held fixed while
// differentiating (Eq. 13 is the gradient of Eq. 12 at constant alpha), so the force is
//   F = -alpha(rho) (x - x_t)                                  (Eq. 13, as a vector)
// whose magnitude alpha ||x - x_t|| is what the paper writes.
#pragma once

#include "iapf/fields/field_result.hpp"

namespace iapf {

template <class S>
struct AttractiveParams {
  /// d_uij of Eq. 12 and 15: the distance to the target at which the gain switches from
  /// alpha_ut1 to alpha_ut2. The paper reuses the formation's expected inter-UAV distance (40 m in
  /// §5.1); [length unit].
  S switch_distance = S(40);
};

/// rho_ui = | ||x_ui - x_t|| - d_uij |, Eq. (15).
template <class S>
inline S attractive_rho(S distance_to_target, const AttractiveParams<S>& p) noexcept {
  return std::abs(distance_to_target - p.switch_distance);
}

/// alpha_ut1 = 1 + e^{-1/rho} inside d_uij, alpha_ut2 = 1 + e^{1/rho} outside, Eq. (14).
/// At rho = 0 the literal 1/rho is infinite; the exponent is capped at `exponent_cap`.
template <class S>
inline S attractive_gain(S distance_to_target, const AttractiveParams<S>& p,
                         S exponent_cap) noexcept {
  const S rho = attractive_rho(distance_to_target, p);
  const S inv_rho = rho > S(1) / exponent_cap ? S(1) / rho : exponent_cap;
  const S sign = distance_to_target < p.switch_distance ? S(-1) : S(1);
  return S(1) + detail::capped_exp(sign * inv_rho, exponent_cap);
}

/// U_uti = 0.5 alpha ||x - x_t||^2, Eq. (12), with the gain `alpha` given (held fixed).
template <class S>
inline S attractive_potential(const Vec3<S>& x, const Vec3<S>& target, S alpha) noexcept {
  return S(0.5) * alpha * (x - target).squaredNorm();
}

/// F_uti = -alpha(rho) e of Eq. (13), from e = x - x_t and its norm ||x - x_t|| (a control step
/// computes that norm once for Eq. 13-15 and Eq. 16-17).
template <class S>
inline FieldForce<S> attractive_force(const Vec3<S>& e, S distance_to_target,
                                      const AttractiveParams<S>& p,
                                      const FieldScales<S>& scales) noexcept {
  const S alpha = attractive_gain(distance_to_target, p, scales.exponent_cap);
  return detail::bounded(Vec3<S>(-alpha * e), scales.force_limit);
}

/// F_uti = -grad U_uti = -alpha(rho) (x - x_t), Eq. (13) with the gain of Eq. (14)-(15).
template <class S>
inline FieldForce<S> attractive_force(const Vec3<S>& x, const Vec3<S>& target,
                                      const AttractiveParams<S>& p,
                                      const FieldScales<S>& scales) noexcept {
  const Vec3<S> e = x - target;
  return attractive_force(e, e.norm(), p, scales);
}

}  // namespace iapf
