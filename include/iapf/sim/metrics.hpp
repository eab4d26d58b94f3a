// Run statistics computed from the simulated states: arrival, separation between UAVs, clearance
// from obstacles, finiteness (RunStatistics); the formation and velocity errors of Eq. 30, the
// Lyapunov function of Eq. 38, and the streaming comparison metrics of §5.2 (FormationMetrics:
// obstacle encounter, formation recovery, velocity consensus, stagnation, collision episodes).
// Pure functions plus small accumulators that allocate only when constructed; no I/O. Every
// definition is in docs/metrics.md.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/sim/graph.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/sim/proximity.hpp"
#include "iapf/sim/scenario.hpp"
#include "iapf/types.hpp"

namespace iapf {

namespace detail {

/// Slack for comparing durations between simulated times t = k dt: 64 ulps of the larger time, so
/// that a hold of exactly 5 s measured as 17.5 - 12.5 is not lost to rounding.
template <class S>
inline S time_slack(S t) noexcept {
  const S a = std::abs(t);
  return S(64) * std::numeric_limits<S>::epsilon() * (a > S(1) ? a : S(1));
}

}  // namespace detail

/// Closest UAV pair now, by scanning every pair (ties: the lexicographically first pair).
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

/// Smallest signed distance from a UAV to an obstacle surface now, by scanning every pair.
template <class S>
Clearance<S> min_clearance(Span<const AgentState<S>> states,
                           Span<const Obstacle<S>> obstacles) noexcept {
  Clearance<S> best;
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      if (!detail::all_finite(states[i].position)) break;  // at no distance from anything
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
      : arrival_time_(n, -S(1)),
        tolerance_(arrival_tolerance),
        speed_(arrival_speed),
        trap_(n),
        control_(n) {}
  /// The same, with the "trapped" thresholds (see TrapRecord): no progress of `progress` metres
  /// towards the target within `window` seconds.
  RunStatistics(std::size_t n, S arrival_tolerance, S arrival_speed, S trapped_window,
                S trapped_progress)
      : RunStatistics(n, arrival_tolerance, arrival_speed) {
    trap_window_ = trapped_window;
    trap_progress_ = trapped_progress;
  }
  /// The same, with the "frozen" threshold (see FrozenRecord): a UAV at least this fast [m/s]
  /// whose position does not change over a step.
  RunStatistics(std::size_t n, S arrival_tolerance, S arrival_speed, S trapped_window,
                S trapped_progress, S frozen_speed)
      : RunStatistics(n, arrival_tolerance, arrival_speed, trapped_window, trapped_progress) {
    frozen_speed_ = frozen_speed;
    frozen_.resize(n);
    last_position_.resize(n);
  }

  void observe(S t, Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
               Span<const Obstacle<S>> obstacles) noexcept {
    observe(t, states, targets, min_separation(states), min_clearance(states, obstacles));
  }
  /// The same, with this instant's min_separation() and min_clearance() already computed (e.g.
  /// by the Simulator's broadphase, so that no all-pairs scan runs).
  void observe(S t, Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
               const Separation<S>& sep, const Clearance<S>& cl) noexcept {
    if (sep.distance < separation_.distance) {
      separation_ = sep;
      separation_time_ = t;
    }
    if (cl.distance < clearance_.distance) {
      clearance_ = cl;
      clearance_time_ = t;
    }
    const bool frozen_check = observations_ > 0 && frozen_.size() == states.size();
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (!all_finite(states[i])) finite_ = false;
      if (i < frozen_.size()) {
        // x1 = x0 + v1 dt (dynamics.hpp) leaves x unchanged with v1 != 0 only when v1 dt is
        // below the rounding of x (coordinates of 1e17 m, a dt of 1e-300 s, ...).
        if (frozen_check && states[i].position == last_position_[i] &&
            states[i].velocity.norm() >= frozen_speed_) {
          FrozenRecord& f = frozen_[i];
          if (f.steps++ == 0) f.first_time = t;
        }
        last_position_[i] = states[i].position;
      }
      // Arrival time: the start of the final stay within tolerance (reset when it leaves).
      const bool arrived = has_arrived(states[i], targets[i]);
      if (arrived) {
        if (arrival_time_[i] < S(0)) arrival_time_[i] = t;
      } else {
        arrival_time_[i] = -S(1);
      }
      if (i < trap_.size()) observe_progress(trap_[i], t, states[i], targets[i], arrived);
    }
    ++observations_;
  }

  /// A contact between two samples (issue 13, item 2): over the step ending at this observation a
  /// UAV pair came closer than the safety distance, or a UAV passed inside an obstacle, while it
  /// was clear at both of the step's samples, so that observe() could not see it (swept.hpp).
  struct SweptContact {
    std::uint32_t uav = 0;    ///< 0-based
    std::uint32_t other = 0;  ///< the other UAV (0-based, > uav) or the obstacle (0-based index)
    S distance = S(0);        ///< the closest approach [m] (signed for obstacles: < 0 inside)
    S time = S(0);            ///< when it was reached [s]
  };
  /// The contacts of one kind between samples over the run: how many (one per pair and step), the
  /// first, and the deepest (smallest distance; for UAV pairs its `other` is a UAV).
  struct BetweenSteps {
    std::size_t count = 0;
    std::optional<S> first_time;
    SweptContact deepest{0, 0, std::numeric_limits<S>::infinity(), S(0)};
  };
  /// Takes the contacts of the step that just ended, each list in any order.
  void observe_between(Span<const SweptContact> uav_pairs,
                       Span<const SweptContact> obstacle_pairs) noexcept {
    const auto take = [](BetweenSteps& b, Span<const SweptContact> list) {
      for (const SweptContact& c : list) {
        if (b.count++ == 0 || c.time < *b.first_time) b.first_time = c.time;
        if (c.distance < b.deepest.distance) b.deepest = c;
      }
    };
    take(uav_uav_between_, uav_pairs);
    take(uav_obstacle_between_, obstacle_pairs);
  }
  const BetweenSteps& uav_uav_between() const noexcept { return uav_uav_between_; }
  const BetweenSteps& uav_obstacle_between() const noexcept { return uav_obstacle_between_; }

  /// "Frozen": steps over which a UAV flying at least frozen_speed [m/s] (the speed after the
  /// step) kept its position bit for bit, its motion lost to rounding (issue 13, item 8: at
  /// coordinates of 1e17 m a 10 m/s UAV never moves). Only with the six-argument constructor.
  struct FrozenRecord {
    std::size_t steps = 0;
    std::optional<S> first_time;  ///< [s] the end of the first such step
    bool frozen() const noexcept { return steps > 0; }
  };
  /// UAV k (0-based); a record with no steps without the frozen check.
  FrozenRecord frozen(std::size_t k) const noexcept {
    return k < frozen_.size() ? frozen_[k] : FrozenRecord{};
  }
  bool any_frozen() const noexcept {
    for (const FrozenRecord& f : frozen_)
      if (f.frozen()) return true;
    return false;
  }

  /// The commands of this instant (one per UAV, applied for the next dt): the peak |u| and the
  /// time at the acceleration limit `limit` (|u| >= limit (1 - 1e-6): saturate() returns exactly
  /// the limit up to rounding).
  void observe_controls(S t, Span<const Vec3<S>> commands, S limit, S dt) noexcept {
    const S at_limit = limit * (S(1) - S(1e-6));
    for (std::size_t i = 0; i < commands.size() && i < control_.size(); ++i) {
      const S u = commands[i].norm();
      ControlRecord& c = control_[i];
      if (u > c.peak) {
        c.peak = u;
        c.peak_time = t;
      }
      if (u >= at_limit) c.time_at_limit += dt;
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

  /// "Trapped": a UAV away from its target (not arrived) that has not come `progress` metres
  /// closer to it for `window` seconds, whatever it does meanwhile (standing still in a local
  /// minimum, jittering, bouncing on a barrier, circling). Slow but steady convergence is not
  /// trapped; a detour that loses distance is trapped only if it lasts the whole window.
  struct TrapRecord {
    S mark_distance = std::numeric_limits<S>::infinity();  ///< distance at the last progress
    S mark_time = S(0);                                      ///< time of the last progress [s]
    std::optional<S> first_time;  ///< start of the first trapped window (its last progress) [s]
    Vec3<S> first_position = Vec3<S>::Zero();  ///< where it was when first found trapped
    S trapped_seconds = S(0);                  ///< total time beyond the window without progress
    bool trapped_now = false;                  ///< trapped at the latest observation
    S last_time = S(0);                        ///< the latest observation [s]
    bool trapped() const noexcept { return first_time.has_value(); }
  };
  const TrapRecord& trap(std::size_t k) const noexcept { return trap_[k]; }
  bool any_trapped() const noexcept {
    for (const TrapRecord& r : trap_)
      if (r.trapped()) return true;
    return false;
  }
  S trapped_window() const noexcept { return trap_window_; }
  S trapped_progress() const noexcept { return trap_progress_; }

  struct ControlRecord {
    S peak = S(0);           ///< largest |u| commanded [m/s^2]
    S peak_time = S(0);      ///< when [s]
    S time_at_limit = S(0);  ///< control steps at the acceleration limit, times dt [s]
  };
  const ControlRecord& control(std::size_t k) const noexcept { return control_[k]; }

 private:
  void observe_progress(TrapRecord& r, S t, const AgentState<S>& s, const Vec3<S>& target,
                        bool arrived) noexcept {
    const S d = (s.position - target).norm();
    if (!(d == d)) return;  // a NaN state is reported as such (all_finite_seen), not as trapped
    if (arrived || d <= r.mark_distance - trap_progress_) {
      r.mark_distance = d;  // progress (or at the target): a new mark
      r.mark_time = t;
      r.trapped_now = false;
      r.last_time = t;
      return;
    }
    if (t - r.mark_time + detail::time_slack(t) >= trap_window_) {
      if (!r.first_time) {
        r.first_time = r.mark_time;
        r.first_position = s.position;
      }
      if (r.trapped_now) r.trapped_seconds += t - r.last_time;
      r.trapped_now = true;
    }
    r.last_time = t;
  }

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
  std::vector<TrapRecord> trap_;
  std::vector<ControlRecord> control_;
  S trap_window_ = S(30), trap_progress_ = S(1);
  std::size_t observations_ = 0;
  BetweenSteps uav_uav_between_, uav_obstacle_between_;
  S frozen_speed_ = S(0.1);
  std::vector<FrozenRecord> frozen_;
  std::vector<Vec3<S>> last_position_;
};

/// One UAV pair at one instant: Fig. 5's relative distance and relative height, and the formation
/// and velocity errors of Eq. 30 (x_hat = x - x', v_hat = v - v', Eq. 26).
template <class S>
struct PairMetrics {
  int uav_a = -1, uav_b = -1;           ///< ids (1-based), uav_a < uav_b
  bool linked = false;                  ///< a_ab > 0 or a_ba > 0
  S distance = S(0);                    ///< ||x_a - x_b|| [m]
  S expected_distance = S(0);           ///< ||x'_a - x'_b|| [m]
  S height_difference = S(0);           ///< z_a - z_b [m] (Fig. 5's relative height, signed)
  S expected_height_difference = S(0);  ///< z'_a - z'_b [m]
  S formation_error = S(0);             ///< ||x_hat_a - x_hat_b|| (Eq. 30, first line) [m]
  S velocity_error = S(0);              ///< ||v_hat_a - v_hat_b|| (Eq. 30, second line) [m/s]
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
  S kinetic = S(0);  ///< 1/2 v_hat^T v_hat
  S consensus =
      S(0);  ///< 1/2 gamma1 x_hat^T L x_hat = 1/4 gamma1 sum_ij a_ij ||x_hat_i - x_hat_j||^2
  S repulsive = S(0);  ///< gamma3 sum_i sum_o U_uopi (Eq. 16)
  S inter_uav = S(0);  ///< 1/2 gamma3 sum_i sum_j U_uij (Eq. 21)
  S total() const noexcept { return kinetic + consensus + repulsive + inter_uav; }
};

namespace detail {

/// for_obstacles of lyapunov_terms(): no culling.
template <class S>
inline auto every_obstacle(Span<const Obstacle<S>> obstacles) noexcept {
  return [obstacles](std::size_t, const auto& f) {
    for (const Obstacle<S>& o : obstacles) f(o);
  };
}

/// lyapunov_terms() over any graph form and any obstacle culling: `for_links(i, f)` calls
/// f(j, a_ij, d_uij) for every j != i with a_ij > 0, in ascending j; `for_obstacles(i, f)` calls
/// f(obstacle) for (at least) every obstacle within d_omax of UAV i, in scenario order (the
/// others contribute exactly 0).
template <class S, class ForLinks, class ForObstacles>
LyapunovTerms<S> lyapunov_terms(Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
                                Span<const Vec3<S>> offsets, Span<const Vec3<S>> expected_velocity,
                                ForLinks&& for_links, ForObstacles&& for_obstacles,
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
    for_obstacles(i, [&](const Obstacle<S>& o) {
      const SurfacePoint<S> sp = closest_surface_point(o, states[i].position);
      const S d = sp.signed_distance / l;
      if (d > rep.d_max) return;
      const S theta = planning_angle(xs, ts, Vec3<S>(o.geometric_centre() / l));
      const S beta =
          repulsive_gain(theta, o.speed() / p.scales.velocity_unit, d, rep, p.scales.exponent_cap);
      v.repulsive += g3 * repulsive_potential(d, (xs - ts).norm(), beta, rep);
    });
    for_links(i, [&](std::size_t j, S a_ij, S d_ij) {
      const Vec3<S> xh_ij = (states[i].position - offsets[i]) - (states[j].position - offsets[j]);
      v.consensus += S(0.25) * p.gains.gamma1 * a_ij * xh_ij.squaredNorm();
      const S d = (states[i].position - states[j].position).norm() / l;
      const S dij = d_ij / l;
      const S rho = inter_uav_rho(d, dij);
      const S gain = d > dij ? inter_uav_attraction_gain(rho, p.scales.exponent_cap)
                             : inter_uav_repulsion_gain(rho, p.scales.exponent_cap);
      v.inter_uav += S(0.5) * g3 * inter_uav_potential(d, a_ij, dij, gain, iu);
    });
  }
  return v;
}

}  // namespace detail

/// V(t) with the graph as dense n x n matrices, a_ij and d_uij (analysis only: O(n m + n^2)).
template <class S>
LyapunovTerms<S> lyapunov_terms(Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
                                Span<const Vec3<S>> offsets, Span<const Vec3<S>> expected_velocity,
                                const MatrixX<S>& adjacency, const MatrixX<S>& expected_distance,
                                Span<const Obstacle<S>> obstacles,
                                const ControllerParams<S>& p) noexcept {
  const std::size_t n = states.size();
  return detail::lyapunov_terms(
      states, targets, offsets, expected_velocity,
      [&](std::size_t i, const auto& f) {
        for (std::size_t j = 0; j < n; ++j) {
          const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
          if (j == i || !(adjacency(ii, jj) > S(0))) continue;
          f(j, adjacency(ii, jj), expected_distance(ii, jj));
        }
      },
      detail::every_obstacle(obstacles), p);
}

/// V(t) with the graph as link lists (graph_links()): O(n m + e) instead of O(n m + n^2).
template <class S>
LyapunovTerms<S> lyapunov_terms(Span<const AgentState<S>> states, Span<const Vec3<S>> targets,
                                Span<const Vec3<S>> offsets, Span<const Vec3<S>> expected_velocity,
                                const SparseGraph<S>& graph, Span<const Obstacle<S>> obstacles,
                                const ControllerParams<S>& p) noexcept {
  const std::size_t n = states.size();
  return detail::lyapunov_terms(
      states, targets, offsets, expected_velocity,
      [&](std::size_t i, const auto& f) {
        if (i >= graph.size()) return;
        for (const Link<S>& l : graph.links(i)) {
          const std::size_t j = SparseGraph<S>::sender(l);
          if (j < n) f(j, l.weight, l.expected_distance);
        }
      },
      detail::every_obstacle(obstacles), p);
}


/// Episodes of a state (e.g. "UAV i closer than the safety distance to UAV j"): how many times
/// some pair entered it, and when the first entry was.
template <class S>
struct EpisodeCount {
  std::size_t count = 0;
  std::optional<S> first_time;  ///< [s] empty while count == 0
};

/// A UAV's first stagnation episode (a local minimum of the field): slower than
/// MetricParams::stagnation_speed while farther than stop.arrival_tolerance from its target,
/// continuously for at least MetricParams::stagnation_time.
template <class S>
struct StagnationRecord {
  std::optional<S> start_time;         ///< [s] start of the first such episode; empty: none
  Vec3<S> position = Vec3<S>::Zero();  ///< [m] where the UAV was at start_time
  bool stagnated() const noexcept { return start_time.has_value(); }
};

/// The closest any UAV came to one obstacle's surface over a run.
template <class S>
struct ObstacleClearance {
  S distance = std::numeric_limits<S>::infinity();  ///< smallest signed distance [m] (< 0: inside)
  int uav = -1;                                     ///< id (1-based); -1 before any observation
  S time = S(0);                                    ///< [s] when (the first time it was reached)
};

/// The formation-recovery time: absolute, and after the last obstacle encounter.
template <class S>
struct RecoveryTime {
  std::optional<S> time;             ///< [s] empty: not recovered (or not for hold_time)
  std::optional<S> after_encounter;  ///< [s] time - last encounter; empty also without encounter
};

/// What FormationMetrics measures at one instant (one row of the CLI's metrics.csv).
template <class S>
struct InstantMetrics {
  /// max over graph edges (a_ij > 0 or a_ji > 0) of ||x_hat_i - x_hat_j|| (Eq. 30, first line)
  /// [m]; 0 when the graph has no edge.
  S max_formation_error = S(0);
  /// max over graph edges of ||v_hat_i - v_hat_j|| (Eq. 30, second line) [m/s]; 0 without edges.
  S max_velocity_error = S(0);
  Separation<S> separation;  ///< closest pair now (distance +inf with fewer than 2 UAVs)
  Clearance<S> clearance;    ///< closest UAV-obstacle now (distance +inf without obstacles)
};

/// Streaming metrics of a run (docs/metrics.md). Construct from the scenario (this allocates,
/// once), then call observe() at every simulated time in increasing order: each call allocates
/// nothing (unless more than n pairs are simultaneously closer than the safety distance, or inside
/// an obstacle) and keeps O(n + m + edges) state (the graph as link lists, graph_links()),
/// whatever the length of the run. The queries are valid after any number of
/// observations and refer to the run so far, as if it ended at the last observed time.
///
/// Every metric is defined from the states alone (positions, velocities, the scenario's offsets,
/// expected velocities, targets, graph and obstacles), never from the algorithm that flew them.
/// Obstacle distances are the exact closed-form signed distances of obstacles.hpp.
template <class S>
class FormationMetrics {
 public:
  FormationMetrics() = default;
  explicit FormationMetrics(const Scenario<S>& sc)
      : n_(sc.size()),
        m_(sc.obstacles.size()),
        params_(sc.metrics),
        controller_(sc.controller),
        encounter_distance_(sc.effective_encounter_distance()),
        arrival_tolerance_(sc.stop.arrival_tolerance),
        safety_distance_(sc.safety_distance) {
    offsets_.resize(n_);
    expected_velocity_.resize(n_);
    targets_.resize(n_);
    for (std::size_t k = 0; k < n_; ++k) {
      offsets_[k] = sc.uavs[k].formation_offset;
      expected_velocity_[k] = sc.uavs[k].expected_velocity;
      targets_[k] = sc.uavs[k].target;
    }
    graph_ = graph_links(sc);
    const auto pairs = graph_.undirected_edges();
    edges_.reserve(pairs.size());
    for (const auto& [i, j] : pairs)
      edges_.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    close_before_.reserve(n_);
    inside_before_.reserve(n_);
    scan_.reserve(n_, m_);
    stagnation_.assign(n_, StagnationRecord<S>{});
    slow_since_.assign(n_, std::optional<S>{});
    slow_position_.assign(n_, Vec3<S>::Zero());
    obstacle_min_.assign(m_, ObstacleClearance<S>{});
  }

  // ---- per instant (pure: no history) -------------------------------------------------------

  /// Eq. 30's errors over the graph edges, the closest pair and the closest UAV-obstacle now.
  InstantMetrics<S> instant(Span<const AgentState<S>> states,
                            Span<const Obstacle<S>> obstacles) const noexcept {
    InstantMetrics<S> m;
    const std::size_t n = states.size() < n_ ? states.size() : n_;
    const std::size_t no = obstacles.size() < m_ ? obstacles.size() : m_;
    m.separation = min_separation(Span<const AgentState<S>>(states.data(), n));
    m.clearance = min_clearance(Span<const AgentState<S>>(states.data(), n),
                                Span<const Obstacle<S>>(obstacles.data(), no));
    edge_errors(Span<const AgentState<S>>(states.data(), n), m);
    return m;
  }

  /// The same from this instant's proximity (all_pairs_proximity() or the Simulator's
  /// broadphase, Simulator::proximity()): separation and clearance are taken from `px`, Eq. 30's
  /// errors run over the graph edges; O(edges) instead of O(n^2 + n m). Equal to the overload
  /// above for the states `px` was computed from.
  InstantMetrics<S> instant(Span<const AgentState<S>> states,
                            const Proximity<S>& px) const noexcept {
    InstantMetrics<S> m;
    const std::size_t n = states.size() < n_ ? states.size() : n_;
    m.separation = px.separation;
    m.clearance = px.clearance;
    edge_errors(Span<const AgentState<S>>(states.data(), n), m);
    return m;
  }

  /// UAV pair (a, b) (0-based, a < b) now: distances, heights, Eq. 30's errors (Fig. 5).
  PairMetrics<S> pair(std::size_t a, std::size_t b,
                      Span<const AgentState<S>> states) const noexcept {
    return pair_metrics(a, b, states[a], states[b], offsets_[a], offsets_[b], expected_velocity_[a],
                        expected_velocity_[b], linked(a, b));
  }

  /// V(t) of Eq. 38 now (lyapunov_terms() with the scenario's graph, offsets and controller).
  LyapunovTerms<S> lyapunov(Span<const AgentState<S>> states,
                            Span<const Obstacle<S>> obstacles) const noexcept {
    return lyapunov_terms(states, Span<const Vec3<S>>(targets_.data(), targets_.size()),
                          Span<const Vec3<S>>(offsets_.data(), offsets_.size()),
                          Span<const Vec3<S>>(expected_velocity_.data(), expected_velocity_.size()),
                          graph_, obstacles, controller_);
  }

  /// The graph edges (a, b), 0-based, a < b, with a_ab > 0 or a_ba > 0, sorted
  /// lexicographically: the pairs over which Eq. 30's errors are taken.
  const std::vector<IndexPair>& edges() const noexcept { return edges_; }

  /// a_ab > 0 or a_ba > 0 (0-based ids).
  bool linked(std::size_t a, std::size_t b) const noexcept { return graph_.linked(a, b); }
  /// The graph as link lists (graph_links() of the scenario).
  const SparseGraph<S>& graph() const noexcept { return graph_; }

  // ---- streaming ----------------------------------------------------------------------------

  /// Takes the state at time t (t increasing from call to call): `states` in UAV order, the
  /// obstacles at time t in scenario order. Scans every pair (O(n^2 + n m)); the Simulator
  /// passes its broadphase's Proximity to the overload below instead.
  void observe(S t, Span<const AgentState<S>> states, Span<const Obstacle<S>> obstacles) noexcept {
    const std::size_t n = states.size() < n_ ? states.size() : n_;
    const std::size_t no = obstacles.size() < m_ ? obstacles.size() : m_;
    all_pairs_proximity(Span<const AgentState<S>>(states.data(), n),
                        Span<const Obstacle<S>>(obstacles.data(), no), safety_distance_, scan_);
    observe(t, states, scan_);
  }

  /// The same with this instant's proximity already computed (all_pairs_proximity() or the
  /// broadphase, with safety_distance()): O(n + edges + m + close pairs).
  void observe(S t, Span<const AgentState<S>> states, const Proximity<S>& px) noexcept {
    if (observations_ == 0) first_time_ = t;
    last_time_ = t;
    ++observations_;
    InstantMetrics<S> now;
    const std::size_t n = states.size() < n_ ? states.size() : n_;

    // UAV pairs: separation, collision episodes (entries into distance < safety_distance).
    now.separation = px.separation;
    if (now.separation.distance < separation_.distance) {
      separation_ = now.separation;
      separation_time_ = t;
    }
    enter(uav_uav_, t, count_new(px.close_pairs, close_before_));
    close_before_.assign(px.close_pairs.begin(), px.close_pairs.end());
    edge_errors(Span<const AgentState<S>>(states.data(), n), now);

    // UAV-obstacle pairs: clearance (overall and per obstacle), encounters, collision episodes.
    now.clearance = px.clearance;
    const std::size_t no = px.obstacle_nearest.size() < m_ ? px.obstacle_nearest.size() : m_;
    for (std::size_t o = 0; o < no; ++o) {
      const Nearest<S>& nb = px.obstacle_nearest[o];
      if (nb.index >= 0 && nb.distance < obstacle_min_[o].distance)
        obstacle_min_[o] = {nb.distance, nb.index + 1, t};
    }
    if (now.clearance.distance <= encounter_distance_) last_encounter_ = t;
    enter(uav_obstacle_, t, count_new(px.inside_pairs, inside_before_));
    inside_before_.assign(px.inside_pairs.begin(), px.inside_pairs.end());
    if (now.clearance.distance < clearance_.distance) {
      clearance_ = now.clearance;
      clearance_time_ = t;
    }

    // Start of the current stretch within tolerance (NaN counts as outside).
    track(now.max_formation_error <= params_.formation_tolerance, formation_ok_since_, t);
    track(now.max_velocity_error <= params_.velocity_tolerance, velocity_ok_since_, t);

    // Stagnation: slow, away from the target, for stagnation_time.
    for (std::size_t k = 0; k < n; ++k) {
      const bool slow = states[k].velocity.norm() < params_.stagnation_speed &&
                        (states[k].position - targets_[k]).norm() > arrival_tolerance_;
      if (!slow) {
        slow_since_[k].reset();
        continue;
      }
      if (!slow_since_[k]) {
        slow_since_[k] = t;
        slow_position_[k] = states[k].position;
      }
      if (!stagnation_[k].stagnated() &&
          t - *slow_since_[k] + detail::time_slack(t) >= params_.stagnation_time)
        stagnation_[k] = {slow_since_[k], slow_position_[k]};
    }
    current_ = now;
  }

  // ---- results (of the run so far) ----------------------------------------------------------

  std::size_t observations() const noexcept { return observations_; }
  S first_time() const noexcept { return first_time_; }
  S last_time() const noexcept { return last_time_; }
  /// The instant metrics of the last observe() (equal to instant() of that state).
  const InstantMetrics<S>& current() const noexcept { return current_; }

  /// Last observed time at which some UAV was within encounter_distance() of an obstacle surface
  /// (signed distance <= encounter_distance()); empty if that never happened.
  std::optional<S> last_obstacle_encounter() const noexcept { return last_encounter_; }

  /// The earliest observed t >= last_obstacle_encounter() (>= the first observation without an
  /// encounter) from which max_formation_error stays <= formation_tolerance at every observation
  /// up to the last one, provided last_time() - t >= hold_time. Empty otherwise.
  RecoveryTime<S> formation_recovery() const noexcept {
    RecoveryTime<S> r;
    const S lower = last_encounter_ ? *last_encounter_ : first_time_;
    r.time = held_since(formation_ok_since_, lower);
    if (r.time && last_encounter_) r.after_encounter = *r.time - *last_encounter_;
    return r;
  }

  /// The earliest observed t from which max_velocity_error stays <= velocity_tolerance to the
  /// last observation, provided last_time() - t >= hold_time. Empty otherwise.
  std::optional<S> velocity_consensus_time() const noexcept {
    return held_since(velocity_ok_since_, first_time_);
  }

  /// UAV k (0-based).
  const StagnationRecord<S>& stagnation(std::size_t k) const noexcept { return stagnation_[k]; }
  /// Entries of any UAV pair into distance < safety_distance (an entry: below now, not at the
  /// previous observation; below at the first observation counts as an entry).
  const EpisodeCount<S>& uav_uav_collisions() const noexcept { return uav_uav_; }
  /// Entries of any (UAV, obstacle) pair into signed distance <= 0, counted the same way.
  const EpisodeCount<S>& uav_obstacle_collisions() const noexcept { return uav_obstacle_; }

  const Separation<S>& min_separation_seen() const noexcept { return separation_; }
  S min_separation_time() const noexcept { return separation_time_; }
  const Clearance<S>& min_clearance_seen() const noexcept { return clearance_; }
  S min_clearance_time() const noexcept { return clearance_time_; }
  /// Obstacle o (0-based, scenario order).
  const ObstacleClearance<S>& obstacle_clearance(std::size_t o) const noexcept {
    return obstacle_min_[o];
  }

  std::size_t size() const noexcept { return n_; }
  std::size_t obstacle_count() const noexcept { return m_; }
  const MetricParams<S>& params() const noexcept { return params_; }
  S encounter_distance() const noexcept { return encounter_distance_; }
  S arrival_tolerance() const noexcept { return arrival_tolerance_; }
  S safety_distance() const noexcept { return safety_distance_; }

 private:
  /// Eq. 30's largest errors over the graph edges, in the edges' (lexicographic) order.
  void edge_errors(Span<const AgentState<S>> states, InstantMetrics<S>& m) const noexcept {
    for (const IndexPair& e : edges_) {
      const std::size_t i = e.first, j = e.second;
      if (j >= states.size()) continue;
      const S fe = ((states[i].position - offsets_[i]) - (states[j].position - offsets_[j])).norm();
      const S ve = ((states[i].velocity - expected_velocity_[i]) -
                    (states[j].velocity - expected_velocity_[j]))
                       .norm();
      if (!(fe <= m.max_formation_error)) m.max_formation_error = fe;  // NaN propagates
      if (!(ve <= m.max_velocity_error)) m.max_velocity_error = ve;
    }
  }

  static void enter(EpisodeCount<S>& e, S t, std::size_t entries) noexcept {
    if (entries == 0) return;
    if (e.count == 0) e.first_time = t;
    e.count += entries;
  }

  static void track(bool ok, std::optional<S>& since, S t) noexcept {
    if (!ok)
      since.reset();
    else if (!since)
      since = t;
  }

  std::optional<S> held_since(const std::optional<S>& since, S lower) const noexcept {
    if (!since) return std::nullopt;
    const S t = *since > lower ? *since : lower;
    if (!(last_time_ - t + detail::time_slack(last_time_) >= params_.hold_time))
      return std::nullopt;
    return t;
  }

  // Configuration (set by the constructor).
  std::size_t n_ = 0, m_ = 0;
  MetricParams<S> params_;
  ControllerParams<S> controller_;
  S encounter_distance_ = S(0), arrival_tolerance_ = S(1), safety_distance_ = S(0);
  std::vector<Vec3<S>> offsets_, expected_velocity_, targets_;
  SparseGraph<S> graph_;          ///< a_ij > 0 with d_uij, per UAV (O(n + e))
  std::vector<IndexPair> edges_;  ///< graph edges i < j (a_ij > 0 or a_ji > 0), sorted

  // State.
  std::size_t observations_ = 0;
  S first_time_ = S(0), last_time_ = S(0);
  InstantMetrics<S> current_;
  std::vector<IndexPair> close_before_, inside_before_;  ///< the previous observation's lists
  Proximity<S> scan_;                                    ///< buffer of the all-pairs observe()
  std::vector<std::optional<S>> slow_since_;
  std::vector<Vec3<S>> slow_position_;
  std::vector<StagnationRecord<S>> stagnation_;
  std::vector<ObstacleClearance<S>> obstacle_min_;
  EpisodeCount<S> uav_uav_, uav_obstacle_;
  Separation<S> separation_;
  S separation_time_ = S(0);
  Clearance<S> clearance_;
  S clearance_time_ = S(0);
  std::optional<S> last_encounter_, formation_ok_since_, velocity_ok_since_;
};

}  // namespace iapf
