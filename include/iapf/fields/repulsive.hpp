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

#include <algorithm>
#include <cstddef>
#include <limits>

#include "iapf/fields/field_result.hpp"
#include "iapf/lanes.hpp"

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

namespace detail {

/// atan(z) for |z| <= 0.66: Cephes' z + z^3 P(z^2) / Q(z^2), a degree 4/5 minimax rational whose
/// approximation error is below 2.6e-18 relative (S. L. Moshier, Cephes Math Library, atan.c).
inline double atan_core(double z) noexcept {
  const double w = z * z;
  const double num = (((-8.750608600031904122785e-1 * w - 1.615753718733365076637e1) * w -
                       7.500855792314704667340e1) *
                          w -
                      1.228866684490136173410e2) *
                         w -
                     6.485021904942025371773e1;
  const double den = ((((w + 2.485846490142306297962e1) * w + 1.650270098316988542046e2) * w +
                       4.328810604912902668951e2) *
                          w +
                      4.853903996359136964868e2) *
                         w +
                     1.945506571482613964425e2;
  return z + z * (w * num / den);
}

/// atan2(y, x) for y >= 0, i.e. an angle in [0, pi], without the libm call: the octant reduction
/// to atan(min/max) and Cephes' range reduction to |z| <= 0.66 (one division each), then
/// atan_core(). Max deviation from std::atan2 (glibc 2.36) over a dense sweep of [0, pi], angles
/// down to 1e-300 rad from 0, pi/2 and pi, and random (y, x) over 40 decades: 4.5e-16 rad, 2 ulp
/// of the result (tests/fields/test_repulsive.cpp, "atan2_upper"). y = x = 0, infinite and NaN
/// arguments go to std::atan2 itself.
inline double atan2_upper(double y, double x) noexcept {
  constexpr double pi_hi = 3.141592653589793116e+00, pi_lo = 1.224646799147353207e-16;
  constexpr double pio2_hi = 1.570796326794896558e+00, pio2_lo = 6.123233995736766036e-17;
  constexpr double pio4_hi = 7.853981633974482790e-01, pio4_lo = 3.061616997868383018e-17;
  const double ax = std::abs(x);
  const double lo = std::min(ax, y);  // minsd / maxsd: no branch
  const double hi = std::max(ax, y);
  if (!(hi > 0.0 && hi <= std::numeric_limits<double>::max() && y >= 0.0)) return std::atan2(y, x);
  // Selections are written as products with 0.0 / 1.0, which are exact.
  // atan(lo / hi) = base + atan(z), z = lo / hi in [0, 0.66] or (lo - hi) / (lo + hi) in
  // (-0.205, 0] with base pi/4.
  const double reduce = static_cast<double>(lo > 0.66 * hi);
  const double z = (lo - reduce * hi) / (hi + reduce * lo);
  const double core = atan_core(z);
  // theta = c + sign (base + core): (c, sign) = (0, +) for x >= y, (pi, -) for -x >= y,
  // (pi/2, -) for 0 <= x < y, (pi/2, +) for -y < x < 0.
  const double swap = static_cast<double>(ax < y);
  const double negative = static_cast<double>(x < 0.0);
  const double c_hi = swap * pio2_hi + (1.0 - swap) * negative * pi_hi;
  const double c_lo = swap * pio2_lo + (1.0 - swap) * negative * pi_lo;
  const double sign = 1.0 - 2.0 * std::abs(swap - negative);
  return (c_hi + sign * (reduce * pio4_hi)) + (c_lo + sign * (reduce * pio4_lo + core));
}

/// The same for any scalar: float is evaluated in double and rounded (within 1 float ulp of
/// std::atan2), other types use std::atan2.
template <class S>
inline S atan2_upper(S y, S x) noexcept {
  if constexpr (std::is_same_v<S, float>) {
    return static_cast<float>(atan2_upper(static_cast<double>(y), static_cast<double>(x)));
  } else {
    return std::atan2(y, x);
  }
}

}  // namespace detail

/// Planning angle theta_ui of Eq. (20): the angle at the UAV between the directions to the target
/// and to the obstacle's geometric centre x_o. Evaluated as atan2(|a x b|, a . b), which equals the
/// paper's arccos of the law of cosines but stays accurate near 0 and pi; the atan2 is
/// detail::atan2_upper (within 2 ulp of std::atan2, see there). Degenerate (UAV at the target or
/// at x_o): 0, so that beta falls back to 1 + 0 = 1.
template <class S>
inline S planning_angle(const Vec3<S>& x, const Vec3<S>& target,
                        const Vec3<S>& obstacle_centre) noexcept {
  const Vec3<S> a = target - x;
  const Vec3<S> b = obstacle_centre - x;
  const S tiny = detail::tiny_length<S>();
  if (a.norm() <= tiny || b.norm() <= tiny) return S(0);
  return detail::atan2_upper(a.cross(b).norm(), a.dot(b));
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

/// What Eq. 17 and 20 need from the UAV and its target alone: r = ||x - x_t|| does not depend on
/// the obstacle, so a control step computes these once and shares them over o = 1..m.
template <class S>
struct RepulsiveTargetTerms {
  Vec3<S> x = Vec3<S>::Zero();          ///< x_ui [length unit]
  Vec3<S> to_target = Vec3<S>::Zero();  ///< x_t - x_ui: the first side of theta (Eq. 20)
  bool at_target = true;                ///< ||x_t - x|| <= tiny_length: theta = 0 (degenerate)
  S r_q = S(0);                         ///< r^q, the influence factor of Eq. 16-17
  /// 0.5 q r^(q-1) n_t, n_t = (x - x_t) / r: Eq. 17's second term divided by beta k^2. Zero below
  /// tiny_length, where n_t is undefined.
  Vec3<S> target_pull = Vec3<S>::Zero();
  S inv_d_max = S(0);  ///< 1 / d_omax [1 / length unit]
};

/// The obstacle-independent part of Eq. 17 and 20 at x with target x_t. q = 0.5 (the paper's
/// value) takes a square root instead of std::pow; r^(q-1) is r^q / r.
template <class S>
inline RepulsiveTargetTerms<S> repulsive_target_terms(const Vec3<S>& x, const Vec3<S>& target,
                                                      const RepulsiveParams<S>& p) noexcept {
  RepulsiveTargetTerms<S> t;
  t.x = x;
  t.to_target = target - x;
  const S r = t.to_target.norm();
  const S tiny = detail::tiny_length<S>();
  t.at_target = r <= tiny;
  t.r_q = p.q == S(0.5) ? std::sqrt(r) : std::pow(r, p.q);
  // r^(q-1) diverges at the target for q < 1; below tiny_length the target direction n_t is
  // undefined and the second term is dropped (its direction is zero).
  if (r > tiny) {
    const S inv_r = S(1) / r;
    t.target_pull = (S(0.5) * p.q * t.r_q * inv_r) * (-inv_r * t.to_target);
  }
  t.inv_d_max = S(1) / p.d_max;
  return t;
}

/// Planning angle theta_ui of Eq. (20) from the target terms: the same value as
/// planning_angle(x, target, obstacle_centre).
template <class S>
inline S planning_angle(const RepulsiveTargetTerms<S>& t, const Vec3<S>& obstacle_centre) noexcept {
  const Vec3<S> b = obstacle_centre - t.x;
  const S tiny = detail::tiny_length<S>();
  if (t.at_target || b.squaredNorm() <= tiny * tiny) return S(0);
  return detail::atan2_upper(t.to_target.cross(b).norm(), t.to_target.dot(b));
}

namespace detail {

/// Eq. (17) inside (d_omin, d_omax] with the gain beta given:
///   beta [ k r^q / d^2 n_o - 0.5 q k^2 r^(q-1) n_t ],  k = 1/d - 1/d_omax.
template <class S>
inline FieldForce<S> repulsive_in_region(const RepulsiveTargetTerms<S>& t, S d, const Vec3<S>& n_o,
                                         S beta, const FieldScales<S>& scales) noexcept {
  const S inv_d = S(1) / d;
  const S k = inv_d - t.inv_d_max;
  return bounded(Vec3<S>((beta * k) * ((t.r_q * inv_d * inv_d) * n_o - k * t.target_pull)),
                 scales.force_limit);
}

}  // namespace detail

/// F_uopi of Eq. (17) with the gain of Eq. (18)-(20), given the target terms and the unit vector
/// n_o = grad ||x - x_op|| at fixed x_op. In [0, d_omin] the potential is +infinity and the result
/// is a barrier along the outward normal.
template <class S>
inline FieldForce<S> repulsive_force(const RepulsiveTargetTerms<S>& t, const ObstacleView<S>& o,
                                     const Vec3<S>& n_o, const RepulsiveParams<S>& p,
                                     const FieldScales<S>& scales) noexcept {
  const S d = o.distance;
  if (!(d <= p.d_max)) return {};  // also rejects NaN
  if (d <= p.d_min) return detail::barrier(o.normal);
  const S theta = planning_angle(t, o.centre);
  const S beta = repulsive_gain(theta, o.speed, d, p, scales.exponent_cap);
  return detail::repulsive_in_region(t, d, n_o, beta, scales);
}

/// Up to N obstacles as seen from the UAV, for repulsive_forces(): what Eq. 16-20 need (as in
/// ObstacleView), one array per coordinate so that the lane kernel loads several obstacles at
/// once. Plain arrays without initialisers: a control step fills `size` entries on the stack and
/// pays nothing for the rest.
template <class S, std::size_t N>
struct ObstacleBatch {
  static constexpr std::size_t capacity = N;
  std::size_t size = 0;
  S distance[N];     ///< signed ||x - x_op|| [length unit]
  S normal[3][N];    ///< outward unit normal at x_op (the barrier direction), by coordinate
  S gradient[3][N];  ///< n_o = grad ||x - x_op|| at fixed x_op (Eq. 17), by coordinate
  S centre[3][N];    ///< geometric centre x_o of Eq. 20 [length unit], by coordinate
  S speed[N];        ///< v_o of Eq. 18 [velocity unit]

  bool full() const noexcept { return size == N; }
  /// Appends an obstacle (the caller checks full() first). The first obstacle of each group of
  /// detail::lane_width<S> also fills the group's other lanes with an obstacle out of range
  /// (d = +infinity), so the lane kernel reads only initialised values and adds nothing for them.
  void push(S d, const Vec3<S>& outward_normal, const Vec3<S>& n_o, const Vec3<S>& x_o,
            S v_o) noexcept {
    constexpr std::size_t W = detail::lane_width<S>;
    static_assert(N % W == 0, "a batch holds whole groups of lanes");
    const std::size_t i = size++;
    if (W > 1 && i % W == 0) {
      for (std::size_t j = i + 1; j < i + W; ++j) {
        distance[j] = std::numeric_limits<S>::infinity();
        speed[j] = S(0);
        for (int c = 0; c < 3; ++c) normal[c][j] = gradient[c][j] = centre[c][j] = S(0);
      }
    }
    distance[i] = d;
    speed[i] = v_o;
    for (int c = 0; c < 3; ++c) {
      // coeff(): no range assertion (operator[] would pull assert's printf into a firmware).
      normal[c][i] = outward_normal.coeff(c);
      gradient[c][i] = n_o.coeff(c);
      centre[c][i] = x_o.coeff(c);
    }
  }
  Vec3<S> normal_at(std::size_t i) const noexcept {
    return {normal[0][i], normal[1][i], normal[2][i]};
  }
  Vec3<S> gradient_at(std::size_t i) const noexcept {
    return {gradient[0][i], gradient[1][i], gradient[2][i]};
  }
  Vec3<S> centre_at(std::size_t i) const noexcept {
    return {centre[0][i], centre[1][i], centre[2][i]};
  }
};

namespace detail {

/// repulsive_forces() one obstacle after the other, stage by stage (all planning angles, then all
/// gains, then all forces): the obstacles are independent, and short stages let the processor
/// overlap their long dependency chains (sqrt, atan2, exp, divisions). The path where S has no
/// SIMD lanes (lanes_available), and the reference the lane kernel is tested against.
template <class S, std::size_t N>
inline void repulsive_forces_scalar(const RepulsiveTargetTerms<S>& t, const ObstacleBatch<S, N>& b,
                                    const RepulsiveParams<S>& p, const FieldScales<S>& scales,
                                    ForceSum<S>& sum) noexcept {
  S beta[N];
  const std::size_t n = b.size;
  for (std::size_t i = 0; i < n; ++i) beta[i] = planning_angle(t, b.centre_at(i));  // Eq. 20
  for (std::size_t i = 0; i < n; ++i)                                               // Eq. 18-19
    beta[i] = repulsive_gain(beta[i], b.speed[i], b.distance[i], p, scales.exponent_cap);
  for (std::size_t i = 0; i < n; ++i) {  // Eq. 17
    const S d = b.distance[i];
    if (!(d <= p.d_max)) continue;
    if (d <= p.d_min) {
      sum.add(detail::barrier(b.normal_at(i)));
      continue;
    }
    sum.add(detail::repulsive_in_region(t, d, b.gradient_at(i), beta[i], scales));
  }
}

/// atan_core() on lanes: the same operations, in S.
template <class S>
inline Lanes<S> atan_core(Lanes<S> z) noexcept {
  using L = Lanes<S>;
  const auto c = [](double v) { return L::broadcast(static_cast<S>(v)); };
  const L w = z * z;
  const L num = (((c(-8.750608600031904122785e-1) * w - c(1.615753718733365076637e1)) * w -
                  c(7.500855792314704667340e1)) *
                     w -
                 c(1.228866684490136173410e2)) *
                    w -
                c(6.485021904942025371773e1);
  const L den = ((((w + c(2.485846490142306297962e1)) * w + c(1.650270098316988542046e2)) * w +
                  c(4.328810604912902668951e2)) *
                     w +
                 c(4.853903996359136964868e2)) *
                    w +
                c(1.945506571482613964425e2);
  return z + z * (w * num / den);
}

/// A constant split into S's nearest value and the rest, for the two-part sums of atan2_upper.
struct SplitConstant {
  double hi, lo;  // hi + lo: the constant to ~2^-106
  template <class S>
  S high() const noexcept {
    return static_cast<S>(hi);
  }
  template <class S>
  S low() const noexcept {
    return static_cast<S>((hi - static_cast<double>(static_cast<S>(hi))) + lo);
  }
};

/// atan2_upper() on lanes (y >= 0): for double the same operations as the scalar function, with
/// its selections as lane selects, so a lane equals it (up to fused multiply-adds the compiler
/// may contract); for float evaluated in float (the scalar function rounds a double result), within
/// a few float ulp (tested). Lanes outside its domain (y = x = 0, infinite, NaN) take std::atan2.
template <class S>
inline Lanes<S> atan2_upper(Lanes<S> y, Lanes<S> x) noexcept {
  using L = Lanes<S>;
  constexpr SplitConstant pi{3.141592653589793116e+00, 1.224646799147353207e-16};
  constexpr SplitConstant pio2{1.570796326794896558e+00, 6.123233995736766036e-17};
  constexpr SplitConstant pio4{7.853981633974482790e-01, 3.061616997868383018e-17};
  const L zero = L::broadcast(S(0)), one = L::broadcast(S(1));
  const L ax = abs(x);
  const L lo = min(ax, y), hi = max(ax, y);
  const typename L::Mask reduce = lo > L::broadcast(S(0.66)) * hi;
  const L z = select(reduce, lo - hi, lo) / select(reduce, hi + lo, hi);
  const L core = atan_core(z);
  const typename L::Mask swap = ax < y, negative = x < zero;
  const L c_hi = select(swap, L::broadcast(pio2.high<S>()),
                        select(negative, L::broadcast(pi.high<S>()), zero));
  const L c_lo = select(swap, L::broadcast(pio2.low<S>()),
                        select(negative, L::broadcast(pi.low<S>()), zero));
  const L sign = select(swap, select(negative, one, -one), select(negative, -one, one));
  const L base_hi = select(reduce, L::broadcast(pio4.high<S>()), zero);
  const L base_lo = select(reduce, L::broadcast(pio4.low<S>()), zero);
  L theta = (c_hi + sign * base_hi) + (c_lo + sign * (base_lo + core));
  const typename L::Mask special =
      ~((hi > zero) & (hi <= L::broadcast(std::numeric_limits<S>::max())) & (y >= zero));
  if (special.any()) {
    S ys[L::size], xs[L::size], out[L::size];
    y.store(ys);
    x.store(xs);
    theta.store(out);
    for (std::size_t i = 0; i < L::size; ++i)
      if (special.lane(i)) out[i] = std::atan2(ys[i], xs[i]);
    theta = L::load(out);
  }
  return theta;
}

/// Eq. (17)-(20) for the obstacles of a batch, lane_width<S> at a time, added to `sum`: the
/// operations of repulsive_forces_scalar() on lanes, stage by stage over the groups of lanes (as
/// the scalar kernel goes stage by stage over the obstacles: the groups' sqrt, atan2, exp and
/// division chains overlap), each lane's force added to its own partial sum. The rare lanes
/// (inside d_omin: a barrier; a force above the cap or not finite) are finished one by one in
/// scalar code.
template <class S, std::size_t N>
inline void repulsive_forces_lanes(const RepulsiveTargetTerms<S>& t, const ObstacleBatch<S, N>& b,
                                   const RepulsiveParams<S>& p, const FieldScales<S>& scales,
                                   ForceSum<S>& sum) noexcept {
  using L = Lanes<S>;
  using Mask = typename L::Mask;
  constexpr std::size_t W = L::size;
  const std::size_t groups = (b.size + W - 1) / W;  // the last one padded by push()
  const L zero = L::broadcast(S(0)), one = L::broadcast(S(1));
  const L d_min = L::broadcast(p.d_min), d_max = L::broadcast(p.d_max);
  L stage[N / W];  // theta, then beta, of each group
  {  // Eq. 20: theta = atan2(|a x b|, a . b), a = x_t - x, b = x_o - x (planning_angle()).
    const L a[3] = {L::broadcast(t.to_target.x()), L::broadcast(t.to_target.y()),
                    L::broadcast(t.to_target.z())};
    const L x[3] = {L::broadcast(t.x.x()), L::broadcast(t.x.y()), L::broadcast(t.x.z())};
    const L tiny2 = L::broadcast(tiny_length<S>() * tiny_length<S>());
    const Mask at_target = Mask::all(t.at_target);
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t k = g * W;
      const L bx = L::load(b.centre[0] + k) - x[0], by = L::load(b.centre[1] + k) - x[1],
              bz = L::load(b.centre[2] + k) - x[2];
      const L cx = a[1] * bz - a[2] * by, cy = a[2] * bx - a[0] * bz, cz = a[0] * by - a[1] * bx;
      const L dot = a[0] * bx + a[1] * by + a[2] * bz;
      const Mask degenerate = at_target | (bx * bx + by * by + bz * bz <= tiny2);
      stage[g] = select(degenerate, zero, atan2_upper(sqrt(cx * cx + cy * cy + cz * cz), dot));
    }
  }
  {  // Eq. 18-19 (repulsive_gain()).
    const Mask use_speed = Mask::all(p.use_obstacle_speed);
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t k = g * W;
      const L d = L::load(b.distance + k), v_o = L::load(b.speed + k), theta = stage[g];
      const L rho = d - d_min;
      const Mask moving = use_speed & (theta > zero) & (v_o > zero) & (d > d_min) & (d <= d_max);
      stage[g] = one + theta * capped_exp(select(moving, v_o - rho, -rho), scales.exponent_cap);
    }
  }
  // Eq. 17 in (d_omin, d_omax] (repulsive_in_region()).
  const L pull[3] = {L::broadcast(t.target_pull.x()), L::broadcast(t.target_pull.y()),
                     L::broadcast(t.target_pull.z())};
  const L r_q = L::broadcast(t.r_q), inv_d_max = L::broadcast(t.inv_d_max);
  LaneForceSum<S> lane_sum(scales.force_limit);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t k = g * W;
    const L d = L::load(b.distance + k);
    const L inv_d = one / d;
    const L kd = inv_d - inv_d_max;
    const L bk = stage[g] * kd, a = r_q * inv_d * inv_d;
    L f[3];
    for (int c = 0; c < 3; ++c) f[c] = bk * (a * L::load(b.gradient[c] + k) - kd * pull[c]);
    lane_sum.add(f, (d > d_min) & (d <= d_max), d <= d_min, b.size - k, sum,
                 [&](std::size_t i) { return b.normal_at(k + i); });
  }
  lane_sum.finish(sum);
}

}  // namespace detail

/// Eq. (17)-(20) for every obstacle of a batch, added to `sum`: the values of
/// repulsive_force(t, view_i, n_o_i, p, scales) for each i, up to rounding (the order of the sum;
/// in float the lanes' planning angle). With SIMD lanes for S (lanes_available) several obstacles
/// per instruction, otherwise one after the other.
template <class S, std::size_t N>
inline void repulsive_forces(const RepulsiveTargetTerms<S>& t, const ObstacleBatch<S, N>& b,
                             const RepulsiveParams<S>& p, const FieldScales<S>& scales,
                             ForceSum<S>& sum) noexcept {
  // Fewer obstacles than lanes: the scalar loop (a padded group measured slower than one
  // obstacle alone).
  if constexpr (detail::lanes_available<S>) {
    if (b.size >= detail::lane_width<S>) {
      detail::repulsive_forces_lanes(t, b, p, scales, sum);
      return;
    }
  }
  detail::repulsive_forces_scalar(t, b, p, scales, sum);
}

/// The same, with n_o computed from x and x_op: grad ||x - x_op|| at fixed x_op is the surface
/// normal for the closest point and the centre-line direction for the paper's literal intersection
/// point. Falls back to the normal when x is within tiny_length of x_op.
template <class S>
inline FieldForce<S> repulsive_force(const RepulsiveTargetTerms<S>& t, const ObstacleView<S>& o,
                                     const RepulsiveParams<S>& p,
                                     const FieldScales<S>& scales) noexcept {
  if (!(o.distance <= p.d_max) || o.distance <= p.d_min)
    return repulsive_force(t, o, o.normal, p, scales);  // zero or barrier: n_o is not used
  Vec3<S> n_o = detail::unit_or_zero(Vec3<S>(t.x - o.surface_point));
  if (n_o.isZero()) n_o = o.normal;
  return repulsive_force(t, o, n_o, p, scales);
}

/// F_uopi of Eq. (17) with the gain of Eq. (18)-(20) at UAV position x with target x_t. In
/// [0, d_omin] the potential is +infinity and the result is a barrier along the outward normal.
template <class S>
inline FieldForce<S> repulsive_force(const Vec3<S>& x, const Vec3<S>& target,
                                     const ObstacleView<S>& o, const RepulsiveParams<S>& p,
                                     const FieldScales<S>& scales) noexcept {
  if (!(o.distance <= p.d_max) || o.distance <= p.d_min)
    return repulsive_force(RepulsiveTargetTerms<S>(), o, o.normal, p, scales);
  return repulsive_force(repulsive_target_terms(x, target, p), o, p, scales);
}

}  // namespace iapf
