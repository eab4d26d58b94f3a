// A crowded world of n UAVs and m obstacles with a ring graph, and the graph given as the YAML
// loader converts a dense matrix or as edges written by hand: the scenarios of the simulator's
// bit-identity tests (tests/sim/test_simulator.cpp), of validate() (test_scenario.cpp) and of the
// metrics' graph (test_metrics.cpp).
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "iapf/sim/graph.hpp"
#include "iapf/sim/scenario.hpp"

namespace iapf_test {

using namespace iapf;

/// The ring graph i +- 1, i +- 2 of n UAVs as a dense adjacency matrix (unit weights).
template <class S = double>
MatrixX<S> ring_adjacency(std::size_t n) {
  const auto ni = static_cast<Eigen::Index>(n);
  MatrixX<S> a = MatrixX<S>::Zero(ni, ni);
  for (Eigen::Index i = 0; i < ni; ++i)
    for (Eigen::Index s : {1, 2}) {
      const Eigen::Index j = (i + s) % ni;
      if (j != i) a(i, j) = a(j, i) = 1;
    }
  return a;
}

/// Gives the scenario a graph as the YAML loader converts graph.adjacency (and a matrix
/// graph.expected_distance): the matrix checked, then every a_ij > 0 as a directed edge.
template <class S>
void set_adjacency(Scenario<S>& sc, const MatrixX<S>& a, bool undirected,
                   const MatrixX<S>* d = nullptr) {
  REQUIRE(validate_adjacency(a, undirected).empty());
  sc.edges = edges_from_adjacency(a, d);
  sc.undirected = false;
}

/// A crowded world: n UAVs and m obstacles in a cube of side `side`, so that most UAVs sense
/// others and many fly through obstacle fields; a ring graph i +- 1, i +- 2 (ring_adjacency(),
/// undirected); one obstacle in four moving. Seeded: the same scenario on every run. In float
/// the same draws, rounded (the acceptance tests then run in float, so the worlds may differ).
template <class S = double>
Scenario<S> crowded(std::size_t n, std::size_t m, double side, Algorithm algorithm,
                    unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> draw(0, side);
  const auto u = [&] { return static_cast<S>(draw(g)); };
  Scenario<S> sc;
  sc.controller.algorithm = algorithm;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 20;
  sc.controller.classic.influence_distance = 20;
  sc.controller.inter_uav.d_min = 3;
  sc.controller.inter_uav.d_max = 60;
  sc.controller.inter_uav.inner_region = InnerRegion::barrier;
  sc.controller.inter_uav.attraction = InterUavAttraction::deviation;
  sc.controller.unlinked_weight = 1;
  sc.controller.velocity_damping = 0.5;
  sc.controller.scales.length_unit = 10;
  sc.dynamics.max_speed = 10;
  sc.dt = 0.05;
  sc.duration = 1e6;
  sc.safety_distance = 4;  // some pairs come closer: collision episodes get exercised
  sc.stop.when_all_arrived = false;
  for (std::size_t o = 0; o < m; ++o) {
    ObstacleTrack<S> t;
    t.body.shape = static_cast<ObstacleShape>(o % 3);
    t.body.radius = S(4) + S(4) * static_cast<S>(o % 4);
    t.body.height = static_cast<S>(side / 2);
    t.body.position = {u(), u(), t.body.shape == ObstacleShape::sphere ? u() : S(0)};
    if (o % 4 == 0) {
      t.moving = true;
      t.end = t.body.position + Vec3<S>(60, -40, 10);
      t.speed = 6;
    }
    sc.obstacles.push_back(t);
  }
  while (sc.uavs.size() < n) {
    UavSpec<S> s;
    s.start.position = {u(), u(), S(5) + u()};
    s.start.velocity = {1, 0.5, 0};
    s.target = s.start.position + Vec3<S>(-150, 80, 0);
    bool ok = true;
    for (const auto& other : sc.uavs)
      ok = ok && (other.start.position - s.start.position).norm() >= 2 * sc.safety_distance;
    for (const auto& t : sc.obstacles)
      ok = ok && closest_surface_point(t.at(0), s.start.position).signed_distance > 3 &&
           (t.moving || closest_surface_point(t.body, s.target).signed_distance > 3);
    if (!ok) continue;
    s.formation_offset = s.start.position;
    sc.uavs.push_back(s);
  }
  set_adjacency(sc, ring_adjacency<S>(n), true);
  return sc;
}

/// The graph of matrix `a` (expected distances `d`, or none) written as edges by hand: each
/// undirected link once, in shuffled order and orientation, or every entry a_ij > 0 when
/// directed; per-edge expected distances when there is a matrix.
inline Scenario<double> with_edges(Scenario<double> sc, const MatrixX<double>& a,
                                   bool undirected, unsigned seed,
                                   const MatrixX<double>* d = nullptr) {
  std::mt19937 g(seed);
  sc.edges.clear();
  sc.undirected = undirected;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      if (i == j || !(a(i, j) > 0) || (undirected && j < i)) continue;
      GraphEdge<double> e;
      e.i = std::size_t(i);
      e.j = std::size_t(j);
      e.weight = a(i, j);
      if (d) e.expected_distance = (*d)(i, j);
      if (undirected && g() % 2) std::swap(e.i, e.j);
      sc.edges.push_back(e);
    }
  std::shuffle(sc.edges.begin(), sc.edges.end(), g);
  return sc;
}

}  // namespace iapf_test
