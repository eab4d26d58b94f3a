// A complete simulation scenario as plain data: UAVs, communication graph, obstacles, parameters,
// time step and stop conditions. Loaders (e.g. the CLI's YAML reader) fill it; validate() checks it
// once, naming each problem by the key path it would have in a scenario file.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/fcl/distance.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/sim/box_grid.hpp"
#include "iapf/sim/communication.hpp"
#include "iapf/sim/graph.hpp"
#include "iapf/sim/sensing.hpp"
#include "iapf/sim/spatial_grid.hpp"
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
  /// [s] a UAV that has not come trapped_progress closer to its target for this long, away from
  /// it, is trapped (RunStatistics::TrapRecord; --check fails on it). 30 s: three times the
  /// longest detour around a 40 m obstacle at 10 m/s.
  S trapped_window = S(30);
  S trapped_progress = S(1);  ///< [m] see trapped_window
  /// [m] a UAV within this signed distance of an obstacle surface "encounters" it. Empty:
  /// controller.repulsive.d_max (inside that obstacle's repulsive field, Eq. 16).
  std::optional<S> encounter_distance;
};

template <class S>
struct Scenario {
  std::string name = "scenario";
  std::vector<UavSpec<S>> uavs;  ///< UAV k has id k + 1, as in the paper
  /// The graph A = [a_ij] (Eq. 42) as its links a_ij > 0 (O(n + e) memory; see GraphEdge):
  /// with `undirected`, each edge sets a_ij = a_ji and each link is listed once; otherwise each
  /// edge is one entry a_ij. An edge without an expected distance takes ||x'_i - x'_j|| from the
  /// formation offsets, which gives §5.1's 40 m and 40 sqrt(3) m for the diamond. A dense matrix
  /// (YAML graph.adjacency) is converted by its loader: validate_adjacency(), then
  /// edges_from_adjacency() with undirected = false. Everything downstream works from
  /// graph_links(). One UAV needs no edges.
  std::vector<GraphEdge<S>> edges;
  bool undirected = true;  ///< §2.3: a weighted undirected graph
  std::vector<ObstacleTrack<S>> obstacles;
  ControllerParams<S> controller;
  /// How each controller computes x_op (YAML `controller.distance_backend`): both are exact.
  DistanceBackend distance_backend = DistanceBackend::closed_form;
  DynamicsParams<S> dynamics;
  S dt = S(0.05);            ///< integration step [s]
  S duration = S(300);       ///< maximum simulated time [s]
  S record_interval = S(0);  ///< [s] between recorded rows; 0 records every step
  /// Other UAVs are sensed (the set N_bar_i(t) of Eq. 27) within this range [m]; <= 0 means
  /// controller.inter_uav.d_max, beyond which Eq. 21 is zero anyway.
  S sensing_range = S(0);
  /// Errors on the sensed states (YAML sensing.position_noise, velocity_noise, seed); zero: none.
  SensingNoise<S> sensing_noise;
  /// The radio (YAML `communication:`); all zero: assumption 2, no delay, no loss.
  CommunicationParams<S> communication;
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
  /// d_uij of the linked pair (i, j) (0-based). This scans the edges (O(e)): for every UAV use
  /// graph_links().
  S expected_distance_between(std::size_t i, std::size_t j) const {
    for (const GraphEdge<S>& e : edges)
      if (e.expected_distance && ((e.i == i && e.j == j) || (undirected && e.i == j && e.j == i)))
        return *e.expected_distance;
    return (uavs[i].formation_offset - uavs[j].formation_offset).norm();
  }
};

/// The scenario's graph as per-UAV link lists (row i: the senders j with a_ij > 0, ascending,
/// with a_ij and d_uij), O(n + e log e). Entries a valid scenario cannot have (out of range, self
/// loops, weights not > 0, repeats: validate() reports them) are left out, so that this never
/// fails. Size n.
template <class S>
SparseGraph<S> graph_links(const Scenario<S>& sc) {
  return SparseGraph<S>(sc.size(), sc.edges, sc.undirected, [&](std::size_t i, std::size_t j) {
    return (sc.uavs[i].formation_offset - sc.uavs[j].formation_offset).norm();
  });
}

/// The per-UAV configuration that scenario gives UAV k (id k + 1): its row of A as links (UAV
/// ids), in ascending j. `links`: graph_links(sc), built once for all UAVs (O(links of k) per
/// call).
template <class S>
UavSetup<S> make_setup(const Scenario<S>& sc, const SparseGraph<S>& links, std::size_t k) {
  UavSetup<S> u;
  u.id = static_cast<int>(k) + 1;
  u.target = sc.uavs[k].target;
  u.formation_offset = sc.uavs[k].formation_offset;
  u.expected_velocity = sc.uavs[k].expected_velocity;
  if (k < links.size()) {
    u.links.assign(links.links(k).begin(), links.links(k).end());
    for (Link<S>& l : u.links) ++l.neighbour;  // sender index j -> UAV id j + 1
  }
  return u;
}

/// The same for one UAV without prepared link lists: O(n + e log e) (so a loop over every UAV
/// should call graph_links() once instead).
template <class S>
UavSetup<S> make_setup(const Scenario<S>& sc, std::size_t k) {
  return make_setup(sc, graph_links(sc), k);
}

namespace detail {

/// validate()'s checks of the sparse form, each with the path of its element in graph.edges.
template <class S>
void validate_edges(const Scenario<S>& sc, IssueCollector& c) {
  const std::size_t n = sc.size();
  const auto at = [](std::size_t e, int k) {
    std::string p = "graph.edges[" + std::to_string(e) + "]";
    return k < 0 ? p : p + "[" + std::to_string(k) + "]";
  };
  const auto id = [](std::size_t k) { return std::to_string(k + 1); };
  for (std::size_t e = 0; e < sc.edges.size(); ++e) {
    const GraphEdge<S>& g = sc.edges[e];
    bool ends = true;
    for (int k = 0; k < 2; ++k) {
      const std::size_t v = k == 0 ? g.i : g.j;
      if (v < n) continue;
      c.add(at(e, k), "UAV index " + std::to_string(v) + " does not exist (" + std::to_string(n) +
                          (n == 1 ? " UAV" : " UAVs") + ", 0-based indices)");
      ends = false;
    }
    if (ends && g.i == g.j)
      c.add(at(e, -1),
            "a self loop (UAV " + id(g.i) + " to itself): the diagonal must be 0 (a_ii = 0)");
    if (!(std::isfinite(g.weight) && g.weight > S(0)))
      c.add(at(e, 2), "weights must be finite and > 0, got " + format_value(g.weight));
    if (g.expected_distance &&
        !(std::isfinite(*g.expected_distance) && *g.expected_distance > S(0)))
      c.add(at(e, 3), "linked UAVs " + id(g.i) + " and " + id(g.j) +
                          " need an expected distance d_uij > 0, got " +
                          format_value(*g.expected_distance));
  }
  // Repeats: the same (i, j), or with `undirected` the same pair either way round.
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::size_t>> keys;
  keys.reserve(sc.edges.size());
  for (std::size_t e = 0; e < sc.edges.size(); ++e) {
    const GraphEdge<S>& g = sc.edges[e];
    keys.push_back({sc.undirected ? std::make_pair(std::min(g.i, g.j), std::max(g.i, g.j))
                                  : std::make_pair(g.i, g.j),
                    e});
  }
  std::sort(keys.begin(), keys.end());  // by key, then edge: a run starts at its first edge
  std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (edge, the first with its key)
  for (std::size_t k = 1, first = 0; k < keys.size(); ++k) {
    if (keys[k].first != keys[first].first) {
      first = k;
      continue;
    }
    repeats.emplace_back(keys[k].second, keys[first].second);
  }
  std::sort(repeats.begin(), repeats.end());
  for (const auto& [e, f] : repeats) {
    const GraphEdge<S>& g = sc.edges[e];
    c.add(at(e, -1), "duplicate edge: UAVs " + id(g.i) + " and " + id(g.j) +
                         " are already linked by graph.edges[" + std::to_string(f) + "]" +
                         (sc.undirected ? " (graph.undirected: list each link once)" : ""));
  }
}

}  // namespace detail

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
  c.non_negative("dynamics.acceleration_lag", sc.dynamics.acceleration_lag);
  validate_sensing_noise(sc.sensing_noise, "sensing", c);
  validate_communication(sc.communication, "communication", c);
  c.positive("stop.arrival_tolerance", sc.stop.arrival_tolerance);
  c.positive("stop.arrival_speed", sc.stop.arrival_speed);
  c.non_negative("stop.hold_time", sc.stop.hold_time);
  if (!(sc.sensing_range >= S(0)) || !std::isfinite(sc.sensing_range))
    c.add("sensing.uav_range", "must be finite and >= 0 (0: controller.inter_uav.d_max)");
  else
    c.non_negative("sensing.uav_range", sc.sensing_range);  // the magnitude window
  c.positive("metrics.formation_tolerance", sc.metrics.formation_tolerance);
  c.positive("metrics.velocity_tolerance", sc.metrics.velocity_tolerance);
  c.non_negative("metrics.hold_time", sc.metrics.hold_time);
  c.positive("metrics.stagnation_speed", sc.metrics.stagnation_speed);
  c.non_negative("metrics.stagnation_time", sc.metrics.stagnation_time);
  c.positive("metrics.trapped_window", sc.metrics.trapped_window);
  c.positive("metrics.trapped_progress", sc.metrics.trapped_progress);
  if (sc.metrics.encounter_distance)
    c.non_negative("metrics.encounter_distance", *sc.metrics.encounter_distance);

  for (std::size_t k = 0; k < n; ++k) {
    const std::string U = "uavs[" + std::to_string(k) + "].";
    c.finite_vector(U + "position", sc.uavs[k].start.position);
    c.finite_vector(U + "velocity", sc.uavs[k].start.velocity);
  }
  for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
    validate(sc.obstacles[k], "obstacles[" + std::to_string(k) + "]", out);
  }

  // Graph: ids in range, no self loops or repeats, weights > 0, spanning tree.
  bool graph_ok = false;
  if (sc.edges.empty() && n > 1) {
    c.add("graph.adjacency", "missing: give graph.adjacency (" + std::to_string(n) + " x " +
                                 std::to_string(n) + ") or graph.edges (the links)");
  } else if (n > 0) {
    const std::size_t before = out.size();
    detail::validate_edges(sc, c);
    if (out.size() == before && !graph_links(sc).has_spanning_tree(sc.undirected))
      c.add("graph.edges",
            "the graph has no spanning tree (assumption 3): some UAV receives no information "
            "from the others");
    graph_ok = true;
  }
  if (graph_ok && out.empty()) {
    const SparseGraph<S> links = graph_links(sc);
    for (std::size_t k = 0; k < n; ++k) {
      // A d_uij an edge gives was checked above: any left is from the offsets.
      for (const Link<S>& l : links.links(k)) {
        const S d = l.expected_distance;
        const std::size_t j = SparseGraph<S>::sender(l);
        if (!(std::isfinite(d) && d > S(0)))
          c.add("uavs[" + std::to_string(j) + "].offset",
                "linked UAVs " + std::to_string(k + 1) + " and " + std::to_string(j + 1) +
                    " need an expected distance d_uij > 0, got " + detail::format_value(d));
      }
      // Controller parameters are shared: report them once; per-UAV vectors per UAV.
      for (auto& issue : Controller<S>::validate(sc.controller, make_setup(sc, links, k),
                                                 "controller", "uavs[" + std::to_string(k) + "]")) {
        if (issue.path.find(".links[") != std::string::npos) continue;  // reported above
        if (k == 0 || issue.path.rfind("controller", 0) != 0) out.push_back(issue);
      }
    }
  }
  if (!out.empty()) return out;

  // Initial geometry: nobody starts inside an obstacle or closer than the safety distance. The
  // candidates come from a column grid of the obstacles' boxes at t = 0 (the broadphase's
  // BoxGrid) and a grid of the start positions (queries widened by detail::query_slack, so
  // culling only drops what the exact test rejects), sorted, so the exact closed-form test reports
  // exactly what, and in the order, the scan of every UAV against every obstacle and UAV would:
  // O((n + m) log + hits) instead of O(n m + n^2).
  const std::size_t m = sc.obstacles.size();
  std::vector<Obstacle<S>> at_start(m);
  for (std::size_t o = 0; o < m; ++o) at_start[o] = sc.obstacles[o].at(S(0));
  BoxGrid<S> tree;
  tree.reserve(m);
  tree.build(
      m, [&](std::size_t o) { return bounding_box(at_start[o]); },
      S(2) * sc.controller.repulsive.d_max);
  std::vector<std::size_t> ids;
  // The obstacles within r of p in index order (every one when p or r is not finite).
  const auto obstacles_near = [&](const Vec3<S>& p, S r) {
    ids.clear();
    if (!detail::all_finite(p) || !std::isfinite(r)) {
      for (std::size_t o = 0; o < m; ++o) ids.push_back(o);
      return;
    }
    tree.for_each_within(p, r + detail::query_slack(r, p.cwiseAbs().maxCoeff()),
                         [&](std::size_t o) { ids.push_back(o); });
    std::sort(ids.begin(), ids.end());
  };
  const S sep = sc.safety_distance;
  const bool pairs = n > 1 && sep > S(0);  // a distance is never < 0 (or < NaN)
  PointGrid<S> grid;
  if (pairs && std::isfinite(sep))
    grid.build(
        n, [&](std::size_t k) -> const Vec3<S>& { return sc.uavs[k].start.position; }, sep);
  std::vector<std::size_t> close;
  // At most kMaxGeometryIssues are listed: n UAVs started at one point are n (n - 1) / 2 pairs,
  // which for 20 000 UAVs took minutes and gigabytes to list (issue 13, item 9).
  constexpr std::size_t kMaxGeometryIssues = 1000;
  std::size_t geometry_issues = 0;
  for (std::size_t k = 0; k < n && geometry_issues <= kMaxGeometryIssues; ++k) {
    const Vec3<S>& p = sc.uavs[k].start.position;
    obstacles_near(p, S(0));
    for (std::size_t o : ids) {
      const S d = closest_surface_point(at_start[o], p).signed_distance;
      if (d <= S(0) && ++geometry_issues <= kMaxGeometryIssues)
        c.add("uavs[" + std::to_string(k) + "].position",
              "starts inside obstacles[" + std::to_string(o) + "] (signed distance " +
                  detail::format_value(d) + " m)");
    }
    if (!pairs) continue;
    close.clear();
    if (std::isfinite(sep)) {
      grid.for_each_near(Box3<S>{p, p}, sep + detail::query_slack(sep, p.cwiseAbs().maxCoeff()),
                         [&](std::size_t j, const Vec3<S>&) {
                           if (j > k) close.push_back(j);
                         });
      std::sort(close.begin(), close.end());
    } else {
      for (std::size_t j = k + 1; j < n; ++j) close.push_back(j);
    }
    for (std::size_t j : close) {
      const S d = (p - sc.uavs[j].start.position).norm();
      if (d < sc.safety_distance && ++geometry_issues <= kMaxGeometryIssues)
        c.add("uavs[" + std::to_string(j) + "].position",
              "starts " + detail::format_value(d) + " m from uavs[" + std::to_string(k) +
                  "], closer than safety.uav_separation (" +
                  detail::format_value(sc.safety_distance) + " m)");
    }
  }
  if (geometry_issues > kMaxGeometryIssues)
    c.add("uavs", "more UAVs start inside obstacles or closer than safety.uav_separation; only "
                  "the first " + std::to_string(kMaxGeometryIssues) + " are listed");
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
  const S target_reach =
      shell - sc.stop.arrival_tolerance > S(0) ? shell - sc.stop.arrival_tolerance : S(0);
  for (std::size_t k = 0; k < n; ++k) {
    obstacles_near(sc.uavs[k].target, target_reach);
    for (std::size_t o : ids) {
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
  }
  return out;
}

}  // namespace iapf
