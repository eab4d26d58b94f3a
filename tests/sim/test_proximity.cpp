// Tests include/iapf/sim/proximity.hpp.
// The all-pairs proximity scan (nearest UAVs, close pairs, obstacle clearances), which the
// broadphase's queries and the metrics' own all-pairs functions must equal bit for bit.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "iapf/sim/broadphase.hpp"
#include "iapf/sim/metrics.hpp"
#include "iapf/sim/proximity.hpp"
#include "support/same_bits.hpp"

using namespace iapf;
using namespace iapf_test;

TEST_CASE("broadphase proximity equals the all-pairs scan, with ties, coincident, far and NaN UAVs",
          "[broadphase]") {
  std::mt19937_64 g(21);
  std::uniform_real_distribution<double> u(-200, 200);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial * 7 % 97);
    std::vector<AgentState<double>> states(n);
    for (auto& s : states) s.position = {u(g), u(g), u(g)};
    // On a coarse lattice, so that equal distances (ties) are common.
    if (trial % 3 == 0)
      for (auto& s : states) s.position = (s.position / 25).array().round().matrix() * 25;
    if (n > 3) states[1].position = states[2].position;  // coincident pair
    if (n > 5) states[4].position = {1e7, -3e6, 2e5};    // a far outlier
    if (n > 7) states[6].position.x() = std::numeric_limits<double>::quiet_NaN();
    std::vector<Obstacle<double>> obstacles(static_cast<std::size_t>(trial % 11));
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      obstacles[o].shape = static_cast<ObstacleShape>(o % 3);
      obstacles[o].position = {u(g), u(g), o % 3 == 0 ? u(g) : -100.0};
      obstacles[o].radius = 5 + 30 * static_cast<double>(o % 4);
      obstacles[o].height = 150;
    }
    const Span<const AgentState<double>> st(states.data(), n);
    const Span<const Obstacle<double>> ob(obstacles.data(), obstacles.size());
    const double safety = 30;

    Proximity<double> ref;
    all_pairs_proximity(st, ob, safety, ref);

    Broadphase<double> bp;
    bp.reset(n, ob, std::vector<char>(obstacles.size(), 0));
    bp.update_uavs(st, 40 + 20 * (trial % 4));
    Proximity<double> px;
    px.uav_nearest.resize(n);
    px.obstacle_nearest.resize(obstacles.size());
    for (std::size_t i = 0; i < n; ++i)
      px.uav_nearest[i] = bp.nearest_uav(st, i, safety, px.close_pairs);
    for (std::size_t o = 0; o < obstacles.size(); ++o)
      px.obstacle_nearest[o] =
          bp.nearest_uav(obstacles[o], static_cast<std::uint32_t>(o), px.inside_pairs);
    detail::reduce_proximity(px);

    INFO("trial " << trial << ", n " << n);
    for (std::size_t i = 0; i < n; ++i) {
      INFO("UAV " << i);
      CHECK(same_bits(px.uav_nearest[i].distance, ref.uav_nearest[i].distance));
      CHECK(px.uav_nearest[i].index == ref.uav_nearest[i].index);
    }
    for (std::size_t o = 0; o < obstacles.size(); ++o) {
      CHECK(same_bits(px.obstacle_nearest[o].distance, ref.obstacle_nearest[o].distance));
      CHECK(px.obstacle_nearest[o].index == ref.obstacle_nearest[o].index);
    }
    CHECK(px.close_pairs == ref.close_pairs);
    CHECK(px.inside_pairs == ref.inside_pairs);
    CHECK(px.separation.uav_a == ref.separation.uav_a);
    CHECK(px.separation.uav_b == ref.separation.uav_b);
    CHECK(px.clearance.uav == ref.clearance.uav);
    CHECK(px.clearance.obstacle == ref.clearance.obstacle);
    // ...and the scan agrees with the metrics' own all-pairs functions.
    CHECK(same_bits(ref.separation.distance, min_separation(st).distance));
    CHECK(ref.separation.uav_a == min_separation(st).uav_a);
    CHECK(ref.separation.uav_b == min_separation(st).uav_b);
    CHECK(same_bits(ref.clearance.distance, min_clearance(st, ob).distance));
    CHECK(ref.clearance.uav == min_clearance(st, ob).uav);
    CHECK(ref.clearance.obstacle == min_clearance(st, ob).obstacle);
  }
}
