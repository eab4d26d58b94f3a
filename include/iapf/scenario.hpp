// A complete simulation scenario as plain data: UAVs, communication graph, obstacles, parameters,
// time step and stop conditions. Loaders (e.g. the CLI's YAML reader) fill it; validate() checks it
// once, naming each problem by the key path it would have in a scenario file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/graph.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/validation.hpp"

namespace iapf {

template <class S>
struct UavSpec {
  AgentState<S> start;                          ///< x_ui(0), v_ui(0) (Table 2)
  Vec3<S> target = Vec3<S>::Zero();             ///< x_t (Table 2) [m]
  Vec3<S> formation_offset = Vec3<S>::Zero();   ///< x'_ui (Eq. 43) [m]
  Vec3<S> expected_velocity = Vec3<S>::Zero();  ///< v'_ui (Eq. 26) [m/s]
};

template <class S>
struct StopConditions {
  S arrival_tolerance = S(1);    ///< a UAV has arrived within this distance of its target [m]
  S arrival_speed = S(1);        ///< ... and slower than this [m/s]
  bool when_all_arrived = true;  ///< end the run once every UAV has arrived and stayed hold_time
  S hold_time = S(0);            ///< [s] how long every UAV must have stayed arrived
};

/// Thresholds of the run metrics (metrics.hpp, docs/metrics.md). They define what the metrics
/// report, never how the UAVs fly. YAML section `metrics:`.
template <class S>
struct MetricParams {
  /// false: the simulator skips FormationMetrics::observe() (O(n^2 + n m) per step) and the run
  /// reports only arrival, separation, clearance and finiteness.
  bool enabled = true;
  /// [m] the formation is kept while the largest ||x_hat_i - x_hat_j|| over graph edges is <= this
  S formation_tolerance = S(2);
  /// [m/s] velocities agree while the largest ||v_hat_i - v_hat_j|| over graph edges is <= this
  S velocity_tolerance = S(0.1);
  /// [s] a recovery or consensus time counts only if the run went on at least this long after it
  S hold_time = S(5);
  S stagnation_speed = S(0.1);  ///< [m/s] slower than this, away from the target: stagnating
  S stagnation_time = S(5);     ///< [s] ... continuously for at least this long: stagnated
  /// [m] a UAV within this signed distance of an obstacle surface "encounters" it. Empty:
  /// controller.repulsive.d_max (inside that obstacle's repulsive field, Eq. 16).
  std::optional<S> encounter_distance;
};

template <class S>
struct Scenario {
  std::string name = "scenario";
  std::vector<UavSpec<S>> uavs;  ///< UAV k has id k + 1, as in the paper
  MatrixX<S> adjacency;          ///< A = [a_ij] (Eq. 42), n x n
  bool undirected = true;        ///< §2.3: a weighted undirected graph; checked when true
  /// d_uij for each linked pair [m], n x n. Empty: ||x'_i - x'_j|| from the formation offsets,
  /// which gives §5.1's 40 m and 40 sqrt(3) m for the diamond.
  MatrixX<S> expected_distance;
  std::vector<ObstacleTrack<S>> obstacles;
  ControllerParams<S> controller;
  DynamicsParams<S> dynamics;
  S dt = S(0.05);            ///< integration step [s]
  S duration = S(300);       ///< maximum simulated time [s]
  S record_interval = S(0);  ///< [s] between recorded rows; 0 records every step
  /// Other UAVs are sensed (the set N_bar_i(t) of Eq. 27) within this range [m]; <= 0 means
  /// controller.inter_uav.d_max, beyond which Eq. 21 is zero anyway.
  S sensing_range = S(0);
  /// Minimum distance two UAVs may ever come to [m]: a check on the result, not a model parameter.
  S safety_distance = S(1);
  StopConditions<S> stop;
  MetricParams<S> metrics;

  std::size_t size() const noexcept { return uavs.size(); }
  S effective_sensing_range() const noexcept {
    return sensing_range > S(0) ? sensing_range : controller.inter_uav.d_max;
  }
  S effective_encounter_distance() const noexcept {
    return metrics.encounter_distance ? *metrics.encounter_distance : controller.repulsive.d_max;
  }
  S expected_distance_between(std::size_t i, std::size_t j) const {
    if (expected_distance.size() > 0) return expected_distance(i, j);
    return (uavs[i].formation_offset - uavs[j].formation_offset).norm();
  }
};

/// The per-UAV configuration that scenario gives UAV k (id k + 1): its row of A as links.
template <class S>
UavSetup<S> make_setup(const Scenario<S>& sc, std::size_t k) {
  UavSetup<S> u;
  u.id = static_cast<int>(k) + 1;
  u.target = sc.uavs[k].target;
  u.formation_offset = sc.uavs[k].formation_offset;
  u.expected_velocity = sc.uavs[k].expected_velocity;
  for (std::size_t j = 0; j < sc.size(); ++j)
    if (j != k && sc.adjacency(k, j) > S(0))
      u.links.push_back(
          {static_cast<int>(j) + 1, sc.adjacency(k, j), sc.expected_distance_between(k, j)});
  return u;
}

/// Every problem in the scenario, each with the key path of a scenario file.
template <class S>
ConfigIssues validate(const Scenario<S>& sc) {
  ConfigIssues out;
  detail::IssueCollector c(out);
  const std::size_t n = sc.size();
  if (n == 0) c.add("uavs", "needs at least one UAV");
  c.positive("time.dt", sc.dt);
  c.positive("time.duration", sc.duration);
  if (sc.dt > S(0) && sc.duration > S(0) && sc.duration < sc.dt)
    c.add("time.duration", "must be at least time.dt (" + detail::format_value(sc.dt) + ")");
  c.non_negative("time.record_interval", sc.record_interval);
  c.non_negative("safety.uav_separation", sc.safety_distance);
  c.positive("dynamics.max_speed", sc.dynamics.max_speed);
  c.positive("stop.arrival_tolerance", sc.stop.arrival_tolerance);
  c.positive("stop.arrival_speed", sc.stop.arrival_speed);
  c.non_negative("stop.hold_time", sc.stop.hold_time);
  if (!(sc.sensing_range >= S(0)) || !std::isfinite(sc.sensing_range))
    c.add("sensing.uav_range", "must be finite and >= 0 (0: controller.inter_uav.d_max)");
  c.positive("metrics.formation_tolerance", sc.metrics.formation_tolerance);
  c.positive("metrics.velocity_tolerance", sc.metrics.velocity_tolerance);
  c.non_negative("metrics.hold_time", sc.metrics.hold_time);
  c.positive("metrics.stagnation_speed", sc.metrics.stagnation_speed);
  c.non_negative("metrics.stagnation_time", sc.metrics.stagnation_time);
  if (sc.metrics.encounter_distance)
    c.non_negative("metrics.encounter_distance", *sc.metrics.encounter_distance);

  for (std::size_t k = 0; k < n; ++k) {
    const std::string U = "uavs[" + std::to_string(k) + "].";
    c.finite_vector(U + "position", sc.uavs[k].start.position);
    c.finite_vector(U + "velocity", sc.uavs[k].start.velocity);
  }
  for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
    const std::string O = "obstacles[" + std::to_string(k) + "]";
    const ObstacleTrack<S>& t = sc.obstacles[k];
    c.finite_vector(O + ".position", t.body.position);
    c.positive(O + ".radius", t.body.radius);
    if (t.body.shape == ObstacleShape::cylinder) c.positive(O + ".height", t.body.height);
    if (t.moving) {
      c.finite_vector(O + ".motion.to", t.end);
      c.positive(O + ".motion.speed", t.speed);
    }
    // Anything else the obstacle module rejects (e.g. an unknown shape value).
    if (out.empty() || out.back().path.rfind(O, 0) != 0)
      if (const char* e = validate(t)) c.add(O, e);
  }

  // Graph: square n x n, weights >= 0, zero diagonal, symmetric if undirected, spanning tree.
  if (sc.adjacency.rows() != static_cast<long>(n) || sc.adjacency.cols() != static_cast<long>(n)) {
    c.add("graph.adjacency", "must be " + std::to_string(n) + " x " + std::to_string(n) +
                                 " (one row and column per UAV), got " +
                                 std::to_string(sc.adjacency.rows()) + " x " +
                                 std::to_string(sc.adjacency.cols()));
  } else {
    for (const auto& e : CommunicationGraph<S>(sc.adjacency).validate(sc.undirected))
      c.add("graph.adjacency" + e.path, e.message);
    if (sc.expected_distance.size() > 0 && (sc.expected_distance.rows() != static_cast<long>(n) ||
                                            sc.expected_distance.cols() != static_cast<long>(n)))
      c.add("graph.expected_distance", "must be " + std::to_string(n) + " x " + std::to_string(n));
    else if (out.empty())
      for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t j = 0; j < n; ++j)
          if (j != k && sc.adjacency(k, j) > S(0)) {
            const S d = sc.expected_distance_between(k, j);
            if (!(std::isfinite(d) && d > S(0)))
              c.add(sc.expected_distance.size() > 0
                        ? "graph.expected_distance[" + std::to_string(k) + "][" +
                              std::to_string(j) + "]"
                        : "uavs[" + std::to_string(j) + "].offset",
                    "linked UAVs " + std::to_string(k + 1) + " and " + std::to_string(j + 1) +
                        " need an expected distance d_uij > 0, got " + detail::format_value(d));
          }
        // Controller parameters are shared: report them once; per-UAV vectors per UAV.
        for (auto& issue : Controller<S>::validate(sc.controller, make_setup(sc, k), "controller",
                                                   "uavs[" + std::to_string(k) + "]")) {
          if (issue.path.find(".links[") != std::string::npos) continue;  // reported above
          if (k == 0 || issue.path.rfind("controller", 0) != 0) out.push_back(issue);
        }
      }
  }
  if (!out.empty()) return out;

  // Initial geometry: nobody starts inside an obstacle or closer than the safety distance.
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      const S d = closest_surface_point(sc.obstacles[o].at(S(0)), sc.uavs[k].start.position)
                      .signed_distance;
      if (d <= S(0))
        c.add("uavs[" + std::to_string(k) + "].position",
              "starts inside obstacles[" + std::to_string(o) + "] (signed distance " +
                  detail::format_value(d) + " m)");
    }
    for (std::size_t j = k + 1; j < n; ++j) {
      const S d = (sc.uavs[k].start.position - sc.uavs[j].start.position).norm();
      if (d < sc.safety_distance)
        c.add("uavs[" + std::to_string(j) + "].position",
              "starts " + detail::format_value(d) + " m from uavs[" + std::to_string(k) +
                  "], closer than safety.uav_separation (" +
                  detail::format_value(sc.safety_distance) + " m)");
    }
  }
  // One step must not carry a UAV through the +infinity shell of an obstacle (tunnelling).
  const S step_length = sc.dynamics.max_speed * sc.dt;
  if (sc.controller.algorithm != Algorithm::classic_apf &&
      !(step_length < sc.controller.repulsive.d_min))
    c.add("time.dt", "dynamics.max_speed * time.dt = " + detail::format_value(step_length) +
                         " m must be below controller.repulsive.d_min (" +
                         detail::format_value(sc.controller.repulsive.d_min) +
                         " m), or a UAV can cross the obstacle shell in one step");
  // A target no UAV can arrive at: inside a static obstacle, or so deep in its +infinity shell
  // (d_omin, A2-A4) that the closest reachable point is farther than stop.arrival_tolerance.
  const S shell =
      sc.controller.algorithm == Algorithm::classic_apf ? S(0) : sc.controller.repulsive.d_min;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      if (sc.obstacles[o].moving) continue;
      const S d = closest_surface_point(sc.obstacles[o].body, sc.uavs[k].target).signed_distance;
      const std::string O = "obstacles[" + std::to_string(o) + "]";
      if (d < S(0))
        c.add("uavs[" + std::to_string(k) + "].target", "lies inside " + O + " (signed distance " +
                                                            detail::format_value(d) +
                                                            " m): the UAV cannot arrive");
      else if (d <= shell - sc.stop.arrival_tolerance)
        c.add("uavs[" + std::to_string(k) + "].target",
              "lies " + detail::format_value(d) + " m from " + O +
                  ", inside its controller.repulsive.d_min (" + detail::format_value(shell) +
                  " m) shell by more than stop.arrival_tolerance (" +
                  detail::format_value(sc.stop.arrival_tolerance) + " m): the UAV cannot arrive");
    }
  return out;
}

}  // namespace iapf
