// Improved second-order consensus protocol on formation offsets and expected velocities,
// Eq. (25)-(26); the basic protocol Eq. (4) is the special case x' = v' = 0.
#pragma once

#include "iapf/types.hpp"

namespace iapf {

/// Protocol gains of Eq. (25) and (27). Defaults are §5.1's values.
template <class S>
struct ConsensusGains {
  S gamma1 = S(0.001);  ///< position coupling gamma_1 > 0 [1/s^2]
  S gamma2 = S(0.5);    ///< velocity coupling gamma_2 > 0 [1/s]
  S gamma3 = S(1);      ///< weight of the IAPF resultant force gamma_3 > 0 [-]
};

/// x_hat = x - x' and v_hat = v - v' of Eq. (26): the deviation of a UAV from its preset formation
/// centre reference vector x' and from its expected velocity v'.
template <class S>
struct FormationError {
  Vec3<S> position = Vec3<S>::Zero();  ///< x_hat_ui [m]
  Vec3<S> velocity = Vec3<S>::Zero();  ///< v_hat_ui [m/s]
};

template <class S>
inline FormationError<S> formation_error(const AgentState<S>& state, const Vec3<S>& offset,
                                         const Vec3<S>& expected_velocity) noexcept {
  return {state.position - offset, state.velocity - expected_velocity};
}

/// One neighbour's term of Eq. (25): -a_ij [gamma1 (x_hat_i - x_hat_j) + gamma2 (v_hat_i -
/// v_hat_j)].
template <class S>
inline Vec3<S> consensus_term(const FormationError<S>& self, const FormationError<S>& neighbour,
                              S weight, const ConsensusGains<S>& g) noexcept {
  return -weight * (g.gamma1 * (self.position - neighbour.position) +
                    g.gamma2 * (self.velocity - neighbour.velocity));
}

}  // namespace iapf
