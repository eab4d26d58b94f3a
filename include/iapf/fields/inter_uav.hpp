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

#include <cstddef>
#include <limits>

#include "iapf/fields/field_result.hpp"
#include "iapf/lanes.hpp"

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

namespace detail {

/// One pair's term of F_uij, Eq. (22), for d = ||x_i - x_j|| in [d_umin, d_umax] with the branch's
/// gain (alpha of Eq. 23 above d_uij, beta below) given.
template <class S>
inline FieldForce<S> inter_uav_in_range(const Vec3<S>& diff, S d, S weight, S expected_distance,
                                        S gain, const InterUavParams<S>& p,
                                        const FieldScales<S>& scales) noexcept {
  // e = diff / d is undefined below tiny_length: such a pair gets no force along e.
  const bool has_direction = d > tiny_length<S>();
  Vec3<S> f = Vec3<S>::Zero();
  if (d > expected_distance) {
    if (p.attraction == InterUavAttraction::literal)
      f = (-weight * gain) * diff;  // -a alpha (x_i - x_j)
    else if (has_direction)
      f = (-weight * gain * (d - expected_distance) / d) * diff;  // -a alpha (d - d_uij) e
  } else if (d < expected_distance && has_direction) {
    const S inv_d = S(1) / d;
    // a beta / d^2 (1/d - 1/d_uij) e
    f = (weight * gain * inv_d * inv_d * (inv_d - S(1) / expected_distance) * inv_d) * diff;
  }
  return bounded(f, scales.force_limit);
}

/// The gain of Eq. (23) for the branch of Eq. 22 that d falls in: alpha = 1 + e^rho above d_uij,
/// beta = 1 + e^-rho otherwise.
template <class S>
inline S inter_uav_gain(S d, S expected_distance, S exponent_cap) noexcept {
  const S rho = inter_uav_rho(d, expected_distance);
  return d > expected_distance ? inter_uav_attraction_gain(rho, exponent_cap)
                               : inter_uav_repulsion_gain(rho, exponent_cap);
}

}  // namespace detail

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
  const S gain = detail::inter_uav_gain(d, expected_distance, scales.exponent_cap);
  return detail::inter_uav_in_range(diff, d, weight, expected_distance, gain, p, scales);
}

/// Up to N UAV pairs (i, j) for inter_uav_forces(): x_i - x_j (one array per coordinate, so that
/// the lane kernel loads several pairs at once), a_ij and d_uij, in arrays without initialisers
/// (a control step fills `size` entries on the stack).
template <class S, std::size_t N>
struct PairBatch {
  static constexpr std::size_t capacity = N;
  std::size_t size = 0;
  S diff[3][N];            ///< x_i - x_j [length unit], by coordinate
  S weight[N];             ///< a_ij of Eq. 21-22
  S expected_distance[N];  ///< d_uij [length unit]

  bool full() const noexcept { return size == N; }
  /// Appends a pair (the caller checks full() first). The first pair of each group of
  /// detail::lane_width<S> also fills the group's other lanes with a pair out of range
  /// (x_i - x_j = (+infinity, 0, 0)), so the lane kernel reads only initialised values and adds
  /// nothing for them.
  void push(const Vec3<S>& xi_minus_xj, S a_ij, S d_uij) noexcept {
    constexpr std::size_t W = detail::lane_width<S>;
    static_assert(N % W == 0, "a batch holds whole groups of lanes");
    const std::size_t i = size++;
    if (W > 1 && i % W == 0) {
      for (std::size_t j = i + 1; j < i + W; ++j) {
        diff[0][j] = std::numeric_limits<S>::infinity();
        diff[1][j] = diff[2][j] = S(0);
        weight[j] = S(0);
        expected_distance[j] = S(1);
      }
    }
    // coeff(): no range assertion (operator[] would pull assert's printf into a firmware).
    for (int c = 0; c < 3; ++c) diff[c][i] = xi_minus_xj.coeff(c);
    weight[i] = a_ij;
    expected_distance[i] = d_uij;
  }
  Vec3<S> diff_at(std::size_t i) const noexcept { return {diff[0][i], diff[1][i], diff[2][i]}; }
};

namespace detail {

/// inter_uav_forces() one pair after the other, stage by stage (distances, gains, forces) so that
/// the pairs' dependency chains (sqrt, exp, divisions) overlap. The path where S has no SIMD lanes
/// (lanes_available), and the reference the lane kernel is tested against.
template <class S, std::size_t N>
inline void inter_uav_forces_scalar(const PairBatch<S, N>& b, const InterUavParams<S>& p,
                                    const FieldScales<S>& scales, ForceSum<S>& sum) noexcept {
  S d[N], gain[N];
  const std::size_t n = b.size;
  for (std::size_t i = 0; i < n; ++i) d[i] = b.diff_at(i).norm();
  for (std::size_t i = 0; i < n; ++i)  // Eq. 23-24
    gain[i] = inter_uav_gain(d[i], b.expected_distance[i], scales.exponent_cap);
  for (std::size_t i = 0; i < n; ++i) {  // Eq. 22
    if (!(d[i] <= p.d_max)) continue;
    if (d[i] < p.d_min) {
      if (p.inner_region == InnerRegion::barrier) sum.add(barrier(b.diff_at(i)));
      continue;
    }
    sum.add(inter_uav_in_range(b.diff_at(i), d[i], b.weight[i], b.expected_distance[i], gain[i],
                               p, scales));
  }
}

/// Eq. (21)-(24) for the pairs of a batch, lane_width<S> at a time, added to `sum`: the
/// operations of inter_uav_forces_scalar() on lanes, stage by stage over the groups of lanes (the
/// groups' sqrt, exp and division chains overlap), each lane's force added to its own partial
/// sum. The rare lanes (a barrier below d_umin; a force above the cap or not finite) are finished
/// one by one in scalar code.
template <class S, std::size_t N>
inline void inter_uav_forces_lanes(const PairBatch<S, N>& b, const InterUavParams<S>& p,
                                   const FieldScales<S>& scales, ForceSum<S>& sum) noexcept {
  using L = Lanes<S>;
  using Mask = typename L::Mask;
  constexpr std::size_t W = L::size;
  const std::size_t groups = (b.size + W - 1) / W;  // the last one padded by push()
  const L zero = L::broadcast(S(0)), one = L::broadcast(S(1));
  L d[N / W], gain[N / W];
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t k = g * W;
    const L ex = L::load(b.diff[0] + k), ey = L::load(b.diff[1] + k), ez = L::load(b.diff[2] + k);
    d[g] = sqrt(ex * ex + ey * ey + ez * ez);
  }
  // Eq. 23-24 (inter_uav_gain()): alpha = 1 + e^rho above d_uij, beta = 1 + e^-rho otherwise.
  for (std::size_t g = 0; g < groups; ++g) {
    const L d_u = L::load(b.expected_distance + g * W);
    const L rho = abs(d[g] - d_u);
    gain[g] = one + capped_exp(select(d[g] > d_u, rho, -rho), scales.exponent_cap);
  }
  // Eq. 22 in [d_umin, d_umax] (inter_uav_in_range()).
  const L d_min = L::broadcast(p.d_min), d_max = L::broadcast(p.d_max);
  const L tiny = L::broadcast(tiny_length<S>());
  const Mask literal = Mask::all(p.attraction == InterUavAttraction::literal);
  const Mask barrier_region = Mask::all(p.inner_region == InnerRegion::barrier);
  LaneForceSum<S> lane_sum(scales.force_limit);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t k = g * W;
    const L e[3] = {L::load(b.diff[0] + k), L::load(b.diff[1] + k), L::load(b.diff[2] + k)};
    const L a = L::load(b.weight + k), d_u = L::load(b.expected_distance + k);
    const L dg = d[g];
    const Mask has_direction = dg > tiny;
    const L inv_d = one / dg;
    const L wg = a * gain[g];
    // Above d_uij: -a alpha (literal) or -a alpha (d - d_uij) / d (deviation, with a direction).
    const L attract = select(literal, -wg, select(has_direction, -wg * (dg - d_u) / dg, zero));
    // Below d_uij, with a direction: a beta / d^2 (1/d - 1/d_uij) / d.
    const L repel = select(has_direction & (dg < d_u),
                           wg * inv_d * inv_d * (inv_d - one / d_u) * inv_d, zero);
    const L scale = select(dg > d_u, attract, repel);
    L f[3];
    for (int c = 0; c < 3; ++c) f[c] = scale * e[c];
    lane_sum.add(f, (dg <= d_max) & ~(dg < d_min), barrier_region & (dg < d_min), b.size - k, sum,
                 [&](std::size_t i) { return b.diff_at(k + i); });
  }
  lane_sum.finish(sum);
}

}  // namespace detail

/// Eq. (21)-(24) for every pair of a batch, added to `sum`: the values of
/// inter_uav_force(x_i, x_j, a_ij, d_uij, p, scales) for each pair, up to rounding (the order of
/// the sum). With SIMD lanes for S (lanes_available) several pairs per
/// instruction, otherwise one after the other.
template <class S, std::size_t N>
inline void inter_uav_forces(const PairBatch<S, N>& b, const InterUavParams<S>& p,
                             const FieldScales<S>& scales, ForceSum<S>& sum) noexcept {
  // Fewer pairs than lanes: the scalar loop (a padded group measured slower than one pair alone).
  if constexpr (detail::lanes_available<S>) {
    if (b.size >= detail::lane_width<S>) {
      detail::inter_uav_forces_lanes(b, p, scales, sum);
      return;
    }
  }
  detail::inter_uav_forces_scalar(b, p, scales, sum);
}

}  // namespace iapf
