// Run statistics computed from the simulated states: arrival, separation between UAVs, clearance
// from obstacles, finiteness. Pure functions plus a small accumulator; no I/O.
#pragma once

#include "iapf/controller.hpp"
#include "iapf/graph.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/types.hpp"

#include <limits>
#include <vector>

namespace iapf {

/// Closest pair of UAVs at one instant.
template <class S>
struct Separation {
  S distance = std::numeric_limits<S>::infinity();
  int uav_a = -1, uav_b = -1;  ///< ids (1-based)
};

template <class S>
Separation<S> min_separation(Span<const AgentState<S>> states) noexcept {
  Separation<S> best;
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t j = i + 1; j < states.size(); ++j) {
      const S d = (states[i].position - states[j].position).norm();
      if (d < best.distance) best = {d, static_cast<int>(i) + 1, static_cast<int>(j) + 1};
    }
  return best;
}

/// Smallest signed distance from a UAV to an obstacle surface at one instant (< 0: inside).
template <class S>
struct Clearance {
  S distance = std::numeric_limits<S>::infinity();
  int uav = -1;       ///< id (1-based)
  int obstacle = -1;  ///< index (0-based, as in the scenario's list)
};

template <class S>
Clearance<S> min_clearance(Span<const AgentState<S>> states,
                           Span<const Obstacle<S>> obstacles) noexcept {
  Clearance<S> best;
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      const S d = closest_surface_point(obstacles[o], states[i].position).signed_distance;
      if (d < best.distance) best = {d, static_cast<int>(i) + 1, static_cast<int>(o)};
    }
  return best;
}

/// Accumulates what the summary reports over a run. Call observe() on every simulated step.
template <class S>
class RunStatistics {
 public:
  RunStatistics() = default;
  RunStatistics(std::size_t n, S arrival_tolerance, S arrival_speed)
      : arrival_time_(n, -S(1)), tolerance_(arrival_tolerance), speed_(arrival_speed) {}

  void observe(S t, Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
               Span<const Obstacle<S>> obstacles) noexcept {
    const Separation<S> sep = min_separation(states);
    if (sep.distance < separation_.distance) {
      separation_ = sep;
      separation_time_ = t;
    }
    const Clearance<S> cl = min_clearance(states, obstacles);
    if (cl.distance < clearance_.distance) {
      clearance_ = cl;
      clearance_time_ = t;
    }
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (!all_finite(states[i])) finite_ = false;
      // Arrival time: the start of the final stay within tolerance (reset when it leaves).
      if (has_arrived(states[i], targets[i])) {
        if (arrival_time_[i] < S(0)) arrival_time_[i] = t;
      } else {
        arrival_time_[i] = -S(1);
      }
    }
  }

  bool has_arrived(const AgentState<S>& s, const Vec3<S>& target) const noexcept {
    return (s.position - target).norm() <= tolerance_ && s.velocity.norm() <= speed_;
  }
  bool all_arrived() const noexcept {
    for (S t : arrival_time_)
      if (t < S(0)) return false;
    return !arrival_time_.empty();
  }
  /// The latest arrival time over all UAVs (negative while any UAV is away).
  S last_arrival_time() const noexcept {
    S latest = -S(1);
    for (S t : arrival_time_) {
      if (t < S(0)) return -S(1);
      latest = t > latest ? t : latest;
    }
    return latest;
  }
  /// Time UAV k (0-based) arrived and stayed, or a negative number if it is not there now.
  S arrival_time(std::size_t k) const noexcept { return arrival_time_[k]; }
  const Separation<S>& min_separation_seen() const noexcept { return separation_; }
  S min_separation_time() const noexcept { return separation_time_; }
  const Clearance<S>& min_clearance_seen() const noexcept { return clearance_; }
  S min_clearance_time() const noexcept { return clearance_time_; }
  bool all_finite_seen() const noexcept { return finite_; }

 private:
  static bool all_finite(const AgentState<S>& s) noexcept {
    return s.position.allFinite() && s.velocity.allFinite();
  }
  std::vector<S> arrival_time_;
  S tolerance_ = S(1), speed_ = S(1);
  Separation<S> separation_;
  S separation_time_ = S(0);
  Clearance<S> clearance_;
  S clearance_time_ = S(0);
  bool finite_ = true;
};

/// One UAV pair at one instant: Fig. 5's relative distance and relative height, and the formation
/// and velocity errors of Eq. 30 (x_hat = x - x', v_hat = v - v', Eq. 26).
template <class S>
struct PairMetrics {
  int uav_a = -1, uav_b = -1;  ///< ids (1-based), uav_a < uav_b
  bool linked = false;         ///< a_ab > 0 or a_ba > 0
  S distance = S(0);           ///< ||x_a - x_b|| [m]
  S expected_distance = S(0);  ///< ||x'_a - x'_b|| [m]
  S height_difference = S(0);  ///< z_a - z_b [m] (Fig. 5's relative height, signed)
  S expected_height_difference = S(0);  ///< z'_a - z'_b [m]
  S formation_error = S(0);    ///< ||x_hat_a - x_hat_b|| (Eq. 30, first line) [m]
  S velocity_error = S(0);     ///< ||v_hat_a - v_hat_b|| (Eq. 30, second line) [m/s]
};

template <class S>
PairMetrics<S> pair_metrics(std::size_t a, std::size_t b, const AgentState<S>& sa,
                            const AgentState<S>& sb, const Vec3<S>& offset_a,
                            const Vec3<S>& offset_b, const Vec3<S>& expected_velocity_a,
                            const Vec3<S>& expected_velocity_b, bool linked) noexcept {
  PairMetrics<S> m;
  m.uav_a = static_cast<int>(a) + 1;
  m.uav_b = static_cast<int>(b) + 1;
  m.linked = linked;
  m.distance = (sa.position - sb.position).norm();
  m.expected_distance = (offset_a - offset_b).norm();
  m.height_difference = sa.position.z() - sb.position.z();
  m.expected_height_difference = offset_a.z() - offset_b.z();
  m.formation_error = ((sa.position - offset_a) - (sb.position - offset_b)).norm();
  m.velocity_error =
      ((sa.velocity - expected_velocity_a) - (sb.velocity - expected_velocity_b)).norm();
  return m;
}

/// The terms of the Lyapunov function V(t) of Eq. 38, evaluated with A4's fields whatever the
/// algorithm (so that it compares algorithms), the gains of Eq. 18 and 23 at the current state
/// (held fixed, as in the paper's differentiation) and lengths in the field length unit.
/// `repulsive` and hence `total` are +infinity while a UAV is inside d_omin (Eq. 16).
template <class S>
struct LyapunovTerms {
  S kinetic = S(0);    ///< 1/2 v_hat^T v_hat
  S consensus = S(0);  ///< 1/2 gamma1 x_hat^T L x_hat = 1/4 gamma1 sum_ij a_ij ||x_hat_i - x_hat_j||^2
  S repulsive = S(0);  ///< gamma3 sum_i sum_o U_uopi (Eq. 16)
  S inter_uav = S(0);  ///< 1/2 gamma3 sum_i sum_j U_uij (Eq. 21)
  S total() const noexcept { return kinetic + consensus + repulsive + inter_uav; }
};

template <class S>
LyapunovTerms<S> lyapunov_terms(Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
                                Span<const Vec3<S>> offsets, Span<const Vec3<S>> expected_velocity,
                                const MatrixX<S>& adjacency, const MatrixX<S>& expected_distance,
                                Span<const Obstacle<S>> obstacles,
                                const ControllerParams<S>& p) noexcept {
  LyapunovTerms<S> v;
  const std::size_t n = states.size();
  const S l = p.scales.length_unit;
  RepulsiveParams<S> rep = p.repulsive;
  rep.d_min /= l;
  rep.d_max /= l;
  InterUavParams<S> iu = p.inter_uav;
  iu.d_min /= l;
  iu.d_max /= l;
  const S g3 = p.gains.gamma3;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3<S> vh = states[i].velocity - expected_velocity[i];
    v.kinetic += S(0.5) * vh.squaredNorm();
    const Vec3<S> xs = states[i].position / l;
    const Vec3<S> ts = targets[i] / l;
    for (const Obstacle<S>& o : obstacles) {
      const SurfacePoint<S> sp = closest_surface_point(o, states[i].position);
      const S d = sp.signed_distance / l;
      if (d > rep.d_max) continue;
      const S theta = planning_angle(xs, ts, Vec3<S>(o.geometric_centre() / l));
      const S beta = repulsive_gain(theta, o.speed() / p.scales.velocity_unit, d, rep,
                                    p.scales.exponent_cap);
      v.repulsive += g3 * repulsive_potential(d, (xs - ts).norm(), beta, rep);
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !(adjacency(i, j) > S(0))) continue;
      const Vec3<S> xh_ij = (states[i].position - offsets[i]) - (states[j].position - offsets[j]);
      v.consensus += S(0.25) * p.gains.gamma1 * adjacency(i, j) * xh_ij.squaredNorm();
      const S d = (states[i].position - states[j].position).norm() / l;
      const S dij = expected_distance(i, j) / l;
      const S rho = inter_uav_rho(d, dij);
      const S gain = d > dij ? inter_uav_attraction_gain(rho, p.scales.exponent_cap)
                             : inter_uav_repulsion_gain(rho, p.scales.exponent_cap);
      v.inter_uav += S(0.5) * g3 * inter_uav_potential(d, adjacency(i, j), dij, gain, iu);
    }
  }
  return v;
}

}  // namespace iapf
