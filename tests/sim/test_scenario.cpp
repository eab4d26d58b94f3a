// Tests include/iapf/sim/scenario.hpp.
// validate(Scenario): the graph as edges (each problem by its key path), the culled geometric
// checks against a scan of every pair, the metrics thresholds.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "iapf/sim/scenario.hpp"
#include "support/bare_scenario.hpp"
#include "support/crowded_scenario.hpp"

using namespace iapf;
using namespace iapf_test;

namespace {

std::vector<std::string> issue_lines(const ConfigIssues& issues) {
  std::vector<std::string> out;
  for (const auto& i : issues) out.push_back(i.path + ": " + i.message);
  return out;
}

}  // namespace

TEST_CASE("validate names each problem of graph.edges", "[simulator][graph][validation]") {
  Scenario<double> sc = crowded(5, 0, 200, Algorithm::iapf_consensus, 27);
  const Scenario<double> ok = with_edges(sc, ring_adjacency(5), true, 3);
  REQUIRE(validate(ok).empty());
  const auto edge = [](std::size_t i, std::size_t j, double w) {
    GraphEdge<double> e;
    e.i = i;
    e.j = j;
    e.weight = w;
    return e;
  };
  SECTION("ids, self loops, weights, expected distances, repeats") {
    Scenario<double> bad = ok;
    bad.edges = {edge(0, 1, 1), edge(1, 2, 1), edge(2, 3, 1), edge(3, 4, 1)};
    bad.edges.push_back(edge(7, 2, 1));   // 4
    bad.edges.push_back(edge(2, 2, 1));   // 5
    bad.edges.push_back(edge(0, 4, -1));  // 6
    bad.edges.push_back(edge(2, 1, 1));   // 7: 1-2 again, the other way round
    bad.edges.push_back(edge(0, 2, 1));   // 8
    bad.edges.back().expected_distance = 0.0;
    bad.edges.push_back(edge(0, 1, 2));  // 9: 0-1 again
    const std::vector<std::string> want = {
        "graph.edges[4][0]: UAV index 7 does not exist (5 UAVs, 0-based indices)",
        "graph.edges[5]: a self loop (UAV 3 to itself): the diagonal must be 0 (a_ii = 0)",
        "graph.edges[6][2]: weights must be finite and > 0, got -1",
        "graph.edges[8][3]: linked UAVs 1 and 3 need an expected distance d_uij > 0, got 0",
        "graph.edges[7]: duplicate edge: UAVs 3 and 2 are already linked by graph.edges[1] "
        "(graph.undirected: list each link once)",
        "graph.edges[9]: duplicate edge: UAVs 1 and 2 are already linked by graph.edges[0] "
        "(graph.undirected: list each link once)",
    };
    CHECK(issue_lines(validate(bad)) == want);
    bad.undirected = false;  // directed: 2 <- 1 and 1 <- 2 are different entries
    const std::vector<std::string> lines = issue_lines(validate(bad));
    CHECK(std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
            return l.find("duplicate") != std::string::npos;
          }) == 1);
  }
  SECTION("no links between several UAVs") {
    Scenario<double> neither = ok;
    neither.edges.clear();
    CHECK(issue_lines(validate(neither)) ==
          std::vector<std::string>{
              "graph.adjacency: missing: give graph.adjacency (5 x 5) or graph.edges (the links)"});
  }
  SECTION("spanning tree: undirected connectivity, directed reachability from a root") {
    Scenario<double> cut = ok;
    cut.edges = {edge(0, 1, 1), edge(1, 2, 1), edge(3, 4, 1)};
    REQUIRE(validate(cut).size() == 1);
    CHECK(validate(cut)[0].path == "graph.edges");
    CHECK_THAT(validate(cut)[0].message, Catch::Contains("no spanning tree"));
    cut.edges.push_back(edge(2, 3, 1));
    CHECK(validate(cut).empty());
    Scenario<double> directed = ok;
    directed.undirected = false;
    directed.edges = {edge(1, 0, 1), edge(2, 1, 1), edge(3, 2, 1), edge(4, 2, 1)};  // from UAV 1
    CHECK(validate(directed).empty());
    directed.edges[0] = edge(2, 0, 1);  // now neither UAV 1 nor UAV 2 receives from anyone
    CHECK_FALSE(validate(directed).empty());
  }
  SECTION("offsets that give a zero expected distance are named as in the dense form") {
    Scenario<double> dense = sc, sparse = ok;
    dense.uavs[3].formation_offset = dense.uavs[2].formation_offset;
    sparse.uavs[3].formation_offset = sparse.uavs[2].formation_offset;
    CHECK(issue_lines(validate(dense)) == issue_lines(validate(sparse)));
    CHECK_FALSE(validate(sparse).empty());
  }
}

namespace {

/// validate()'s geometric checks as they were, scanning every UAV against every obstacle and UAV:
/// the reference the culled checks must equal message for message.
std::vector<std::string> geometry_reference(const Scenario<double>& sc) {
  std::vector<std::string> out;
  const std::size_t n = sc.size();
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      const double d =
          closest_surface_point(sc.obstacles[o].at(0.0), sc.uavs[k].start.position).signed_distance;
      if (d <= 0)
        out.push_back("uavs[" + std::to_string(k) + "].position: starts inside obstacles[" +
                      std::to_string(o) + "] (signed distance " + detail::format_value(d) + " m)");
    }
    for (std::size_t j = k + 1; j < n; ++j) {
      const double d = (sc.uavs[k].start.position - sc.uavs[j].start.position).norm();
      if (d < sc.safety_distance)
        out.push_back("uavs[" + std::to_string(j) + "].position: starts " +
                      detail::format_value(d) + " m from uavs[" + std::to_string(k) +
                      "], closer than safety.uav_separation (" +
                      detail::format_value(sc.safety_distance) + " m)");
    }
  }
  const double shell = sc.controller.repulsive.d_min;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      if (sc.obstacles[o].moving) continue;
      const double d =
          closest_surface_point(sc.obstacles[o].body, sc.uavs[k].target).signed_distance;
      const std::string O = "obstacles[" + std::to_string(o) + "]";
      if (d < 0)
        out.push_back("uavs[" + std::to_string(k) + "].target: lies inside " + O +
                      " (signed distance " + detail::format_value(d) +
                      " m): the UAV cannot arrive");
      else if (d <= shell - sc.stop.arrival_tolerance)
        out.push_back(
            "uavs[" + std::to_string(k) + "].target: lies " + detail::format_value(d) + " m from " +
            O + ", inside its controller.repulsive.d_min (" + detail::format_value(shell) +
            " m) shell by more than stop.arrival_tolerance (" +
            detail::format_value(sc.stop.arrival_tolerance) + " m): the UAV cannot arrive");
    }
  return out;
}

}  // namespace

TEST_CASE("validate's culled geometric checks report exactly what scanning every pair reports",
          "[simulator][validation][broadphase]") {
  std::mt19937_64 g(31);
  std::size_t reported = 0, starts_inside = 0, too_close = 0, targets = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Scenario<double> sc = crowded(40, 0, 200, Algorithm::iapf_consensus, 40 + unsigned(trial));
    std::uniform_real_distribution<double> u(0, 200);
    sc.controller.repulsive.d_min = 2 + trial % 4;  // a shell deeper than the tolerance at times
    sc.stop.arrival_tolerance = 0.5 + 0.5 * (trial % 3);
    sc.safety_distance = trial % 5 == 0 ? 0.0 : 4.0 + 6.0 * (trial % 3);
    for (int o = 0; o < 60; ++o) {
      ObstacleTrack<double> t;
      t.body.shape = static_cast<ObstacleShape>(o % 3);
      t.body.radius = 3 + 5 * (o % 4);
      t.body.height = 40;
      t.body.position = {u(g), u(g), t.body.shape == ObstacleShape::sphere ? u(g) : 0.0};
      if (o % 5 == 0) {
        t.moving = true;
        t.end = t.body.position + Vec3<double>(30, 0, 0);
        t.speed = 2;
      }
      // Some exactly on a start or a target, or just on the d_omin shell around a target.
      if (o % 7 == 1) t.body.position = sc.uavs[std::size_t(o) % sc.size()].start.position;
      if (o % 7 == 2 && t.body.shape == ObstacleShape::sphere)
        t.body.position =
            sc.uavs[std::size_t(o) % sc.size()].target +
            Vec3<double>(t.body.radius + sc.controller.repulsive.d_min - sc.stop.arrival_tolerance,
                         0, 0);
      sc.obstacles.push_back(t);
    }
    // Coincident and near starts; a far outlier.
    sc.uavs[3].start.position = sc.uavs[2].start.position;
    sc.uavs[5].start.position = sc.uavs[4].start.position + Vec3<double>(0, 0, 3.999999);
    sc.uavs[7].start.position = {1e7, -3e6, 2e5};
    const std::vector<std::string> want = geometry_reference(sc);
    const std::vector<std::string> got = issue_lines(validate(sc));
    REQUIRE(got == want);
    reported += want.size();
    for (const std::string& l : want) {
      starts_inside += l.find("starts inside") != std::string::npos;
      too_close += l.find("closer than") != std::string::npos;
      targets += l.find(".target:") != std::string::npos;
    }
  }
  CHECK(starts_inside > 10);  // every kind of message was compared, many times
  CHECK(too_close > 10);
  CHECK(targets > 10);
  CHECK(reported > 50);
}

TEST_CASE("validate names each bad metrics threshold by its key path", "[metrics]") {
  Scenario<double> sc = bare<double>(1);
  sc.metrics.formation_tolerance = 0;
  sc.metrics.velocity_tolerance = -1;
  sc.metrics.hold_time = std::numeric_limits<double>::infinity();
  sc.metrics.stagnation_speed = std::nan("");
  sc.metrics.stagnation_time = -5;
  sc.metrics.encounter_distance = -1;
  std::vector<std::string> paths;
  for (const ConfigIssue& i : validate(sc))
    if (i.path.rfind("metrics.", 0) == 0) paths.push_back(i.path);
  CHECK(paths == std::vector<std::string>{"metrics.formation_tolerance",
                                          "metrics.velocity_tolerance", "metrics.hold_time",
                                          "metrics.stagnation_speed", "metrics.stagnation_time",
                                          "metrics.encounter_distance"});
  sc.metrics = MetricParams<double>{};
  for (const ConfigIssue& i : validate(sc)) CHECK(i.path.rfind("metrics.", 0) != 0);
}
