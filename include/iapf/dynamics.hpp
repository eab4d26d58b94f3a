// Second-order integrator dynamics of each UAV, Eq. (2), with the velocity limit v_max of Eq. (1).
#pragma once

#include "iapf/types.hpp"

namespace iapf {

template <class S>
struct DynamicsParams {
  S max_speed = S(10);  ///< v_uimax of Eq. 1 [m/s] (the paper gives no value: choice)
};

/// One step of x' = v, v' = u (Eq. 2) by semi-implicit (symplectic) Euler:
///   v+ = sat_vmax(v + u dt),   x+ = x + v+ dt.
/// The paper describes exactly this loop (§2.1: the force gives the next velocity, which gives the
/// next position) without naming a scheme. Semi-implicit Euler does not pump energy into the
/// undamped oscillation that Eq. 27 leaves about the targets (explicit Euler would), and the
/// saturation is a projection onto the ball |v| <= v_max.
template <class S>
inline AgentState<S> integrate(const AgentState<S>& s, const Vec3<S>& u, S dt,
                               const DynamicsParams<S>& p) noexcept {
  AgentState<S> next;
  next.velocity = detail::saturate(Vec3<S>(s.velocity + u * dt), p.max_speed);
  next.position = s.position + next.velocity * dt;
  return next;
}

}  // namespace iapf
