// Hand-made scenarios for the run metrics: n UAVs with nothing around them, links and spheres
// added one by one (tests/sim/test_metrics.cpp; test_scenario.cpp, test_simulator.cpp).
#pragma once

#include <cstddef>
#include <optional>

#include "iapf/sim/scenario.hpp"

namespace iapf_test {

using namespace iapf;

template <class S>
constexpr S kDt = S(0.05);

/// n UAVs, no obstacles, targets far away (nobody arrives), all pairs unlinked.
template <class S>
Scenario<S> bare(std::size_t n) {
  Scenario<S> sc;
  sc.uavs.resize(n);
  for (std::size_t k = 0; k < n; ++k) sc.uavs[k].target = Vec3<S>(S(1000), S(0), S(0));
  sc.dt = kDt<S>;
  sc.safety_distance = S(2);
  sc.stop.arrival_tolerance = S(2);
  return sc;
}

/// a_ij = a_ji = 1 (the scenario's graph is undirected).
template <class S>
void link(Scenario<S>& sc, Eigen::Index i, Eigen::Index j) {
  sc.edges.push_back({std::size_t(i), std::size_t(j), S(1), std::nullopt});
}

template <class S>
ObstacleTrack<S> sphere(Vec3<S> centre, S radius) {
  ObstacleTrack<S> t;
  t.body.shape = ObstacleShape::sphere;
  t.body.position = centre;
  t.body.radius = radius;
  return t;
}

}  // namespace iapf_test
