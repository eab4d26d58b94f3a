// V(t) of Eq. 38 pinned to a configuration worked out by hand:
//   V = 1/2 v_hat^T v_hat + 1/2 gamma1 x_hat^T L x_hat
//       + sum_i [ gamma3 sum_o U_uopi + 1/2 gamma3 sum_j U_uij ]
// Every other test of V compares implementations that share lyapunov_terms() (or checks that
// the CSV's V is the sum of its columns), so a wrong factor in it -- gamma3 dropped, beta set to
// 1, the 1/2 of the inter-UAV term turned into 2 -- passed them all. Here each of the four terms
// is compared with a number computed from Eq. 16, 18-21, 23-24 and 38 by hand, through every
// entry point: Simulator::lyapunov() with and without the broadphase,
// FormationMetrics::lyapunov(), and lyapunov_terms() with the dense graph and with link lists.
//
// Tolerance: each term is a sum of at most 6 products of ~10 correctly rounded operations, one
// std::exp, one sqrt and one atan2 (within 2 ulp): relative error < ~30 eps = 7e-15. kRel = 1e-13
// leaves a wide margin; the smallest change any of the mutations above makes is 1e-3 relative.
#include <catch2/catch.hpp>
#include <cmath>
#include <iomanip>
#include <vector>

#include "iapf/sim/metrics.hpp"
#include "iapf/sim/simulator.hpp"

using namespace iapf;

namespace {

constexpr double kRel = 1e-13;

void check_value(const char* what, double got, double want) {
  INFO(what << ": got " << std::setprecision(17) << got << ", hand-worked " << want
            << ", relative error " << std::abs(got - want) / std::abs(want));
  CHECK(std::abs(got - want) <= kRel * std::abs(want));
}

// The configuration (lengths in m, length unit 1 m, velocity unit 1 m/s):
//
//   UAV  position    velocity   offset x'   expected v'   target
//   1    (0, 0, 0)   (1, 2, 2)  (0, 0, 0)   (0, 0, 0)     (16, 0, 0)
//   2    (11, 0, 0)  (2, 0, 0)  (10, 0, 0)  (1, 0, 0)     (27, 0, 0)
//   3    (0, 5, 0)   (0, 0, 0)  (0, 10, 0)  (0, 0, 0)     (16, 5, 0)
//
// Graph (undirected): a_12 = a_21 = 2, a_13 = a_31 = 1, 2-3 unlinked; d_uij from the offsets:
// d_12 = ||(10, 0, 0)|| = 10, d_13 = ||(0, 10, 0)|| = 10.
// One sphere, radius 2, centre (0, -6, 0), moving at 3 m/s along -z (its speed at t = 0 is 3).
// gamma1 = 0.5, gamma3 = 2; d_omin = 2, d_omax = 8, q = 0.5; d_umin = 2, d_umax = 100, Eq. 22
// literal (the defaults).
Scenario<double> hand_worked() {
  Scenario<double> sc;
  sc.uavs.resize(3);
  sc.uavs[0].start.position = {0, 0, 0};
  sc.uavs[0].start.velocity = {1, 2, 2};
  sc.uavs[0].target = {16, 0, 0};
  sc.uavs[1].start.position = {11, 0, 0};
  sc.uavs[1].start.velocity = {2, 0, 0};
  sc.uavs[1].formation_offset = {10, 0, 0};
  sc.uavs[1].expected_velocity = {1, 0, 0};
  sc.uavs[1].target = {27, 0, 0};
  sc.uavs[2].start.position = {0, 5, 0};
  sc.uavs[2].formation_offset = {0, 10, 0};
  sc.uavs[2].target = {16, 5, 0};
  sc.edges = {{0, 1, 2.0, std::nullopt}, {0, 2, 1.0, std::nullopt}};  // undirected
  ObstacleTrack<double> o;
  o.body.shape = ObstacleShape::sphere;
  o.body.position = {0, -6, 0};
  o.body.radius = 2;
  o.moving = true;
  o.end = {0, -6, -30};
  o.speed = 3;
  sc.obstacles.push_back(o);
  sc.controller.gains.gamma1 = 0.5;
  sc.controller.gains.gamma3 = 2;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 8;
  sc.controller.repulsive.q = 0.5;
  sc.controller.inter_uav.d_min = 2;
  sc.controller.inter_uav.d_max = 100;
  sc.controller.inter_uav.attraction = InterUavAttraction::literal;
  sc.controller.inter_uav.inner_region = InnerRegion::zero;
  sc.dt = 0.05;
  sc.duration = 1;
  return sc;
}

// Kinetic, 1/2 v_hat^T v_hat: v_hat = v - v' = (1, 2, 2), (1, 0, 0), (0, 0, 0); squared norms
// 9, 1, 0; 1/2 * (9 + 1 + 0) = 5.
constexpr double kKinetic = 5.0;
// Consensus, 1/2 gamma1 x_hat^T L x_hat = 1/4 gamma1 sum_i sum_j a_ij ||x_hat_i - x_hat_j||^2:
// x_hat = x - x' = (0, 0, 0), (1, 0, 0), (0, -5, 0). Pair 1-2: a = 2, ||x_hat_1 - x_hat_2||^2 = 1;
// pair 1-3: a = 1, ||(0, 5, 0)||^2 = 25. Each pair counts twice (ij and ji):
// 1/4 * 0.5 * (2 * 2 * 1 + 2 * 1 * 25) = 0.125 * 54 = 6.75.
constexpr double kConsensus = 6.75;
// Repulsive, gamma3 sum_i sum_o U_uopi (Eq. 16 with the gain of Eq. 18-20). Surface distances:
// UAV 1: ||(0, 6, 0)|| - 2 = 4 (in (2, 8]); UAV 2: sqrt(11^2 + 6^2) - 2 = sqrt(157) - 2 = 10.53
// > 8; UAV 3: ||(0, 11, 0)|| - 2 = 9 > 8: only UAV 1 contributes.
// UAV 1: r = ||x - x_t|| = 16, r^q = 4; k = 1/4 - 1/8 = 0.125, k^2 = 0.015625; rho = 4 - 2 = 2;
// theta = angle between (16, 0, 0) and (0, -6, 0) = pi/2; moving, v_o - rho = 3 - 2 = 1:
// beta = 1 + (pi/2) e = 1 + 1.5707963267948966192 * 2.7182818284590452354 =
// 5.2698671113367835327; U = 0.5 * beta * 0.015625 * 4 = 0.03125 * 5.2698671113367835327 =
// 0.16468334722927448540; times gamma3 = 2: 0.32936669445854897080.
constexpr double kRepulsive = 0.32936669445854897080;
// Inter-UAV, 1/2 gamma3 sum_i sum_j U_uij (Eq. 21 over the links, gains of Eq. 23-24):
// pair 1-2: d = 11 > d_12 = 10, rho = 1, alpha = 1 + e = 3.7182818284590452354; literal
//   U_12 = U_21 = 0.5 * 2 * 3.7182818284590452354 * 11^2 = 449.91210124354447348;
//   1/2 * 2 * (U_12 + U_21) = 899.82420248708894696;
// pair 1-3: d = 5 < d_13 = 10, rho = 5, beta = 1 + e^(-5) = 1.0067379469990854671;
//   k = 1/5 - 1/10 = 0.1, U_13 = U_31 = 0.5 * 1 * 1.0067379469990854671 * 0.01 =
//   0.0050336897349954273355; 1/2 * 2 * (U_13 + U_31) = 0.010067379469990854671;
// sum: 899.82420248708894696 + 0.010067379469990854671 = 899.83426986655893781.
constexpr double kInterUav = 899.83426986655893781;
// V = 5 + 6.75 + 0.32936669445854897080 + 899.83426986655893781 = 911.91363656101748678.
constexpr double kTotal = 911.91363656101748678;

void check_terms(const LyapunovTerms<double>& v) {
  check_value("kinetic", v.kinetic, kKinetic);
  check_value("consensus", v.consensus, kConsensus);
  check_value("repulsive", v.repulsive, kRepulsive);
  check_value("inter_uav", v.inter_uav, kInterUav);
  check_value("total", v.total(), kTotal);
}

}  // namespace

TEST_CASE("V(t) of Eq. 38 equals its hand-worked value term by term, in every entry point",
          "[metrics][lyapunov]") {
  const Scenario<double> sc = hand_worked();
  SECTION("Simulator::lyapunov with the broadphase") {
    SimulatorOptions o;
    o.broadphase_min_bodies = 0;  // the grids even for this small scene
    const Simulator<double> sim(sc, o);
    REQUIRE(sim.uses_broadphase());
    check_terms(sim.lyapunov());
  }
  SECTION("Simulator::lyapunov without the broadphase") {
    SimulatorOptions o;
    o.broadphase = false;
    const Simulator<double> sim(sc, o);
    check_terms(sim.lyapunov());
  }
  std::vector<AgentState<double>> x;
  std::vector<Vec3<double>> targets, offsets, ev;
  for (const UavSpec<double>& u : sc.uavs) {
    x.push_back(u.start);
    targets.push_back(u.target);
    offsets.push_back(u.formation_offset);
    ev.push_back(u.expected_velocity);
  }
  std::vector<Obstacle<double>> ob{sc.obstacles[0].at(0)};
  REQUIRE(ob[0].speed() == 3.0);
  const Span<const AgentState<double>> xs(x.data(), x.size());
  const Span<const Obstacle<double>> os(ob.data(), ob.size());
  SECTION("FormationMetrics::lyapunov") {
    check_terms(FormationMetrics<double>(sc).lyapunov(xs, os));
  }
  SECTION("lyapunov_terms, dense graph") {
    MatrixX<double> aij = MatrixX<double>::Zero(3, 3);
    aij(0, 1) = aij(1, 0) = 2;
    aij(0, 2) = aij(2, 0) = 1;
    MatrixX<double> dij = MatrixX<double>::Zero(3, 3);
    dij(0, 1) = dij(1, 0) = 10;
    dij(0, 2) = dij(2, 0) = 10;
    check_terms(lyapunov_terms(xs, Span<const Vec3<double>>(targets),
                               Span<const Vec3<double>>(offsets), Span<const Vec3<double>>(ev),
                               aij, dij, os, sc.controller));
  }
  SECTION("lyapunov_terms, link lists") {
    check_terms(lyapunov_terms(xs, Span<const Vec3<double>>(targets),
                               Span<const Vec3<double>>(offsets), Span<const Vec3<double>>(ev),
                               graph_links(sc), os, sc.controller));
  }
}

TEST_CASE("V(t) of Eq. 38: A3's repulsion (no obstacle speed) changes only the gain beta",
          "[metrics][lyapunov]") {
  // V is evaluated with A4's fields whatever the algorithm, but RepulsiveParams'
  // use_obstacle_speed = false (A3's reading of Eq. 18) takes the static branch:
  // beta = 1 + (pi/2) e^(-2) = 1 + 1.5707963267948966192 * 0.13533528323661269189 =
  // 1.2125841657938181642; U = 0.03125 * 1.2125841657938181642 = 0.037893255181056817631;
  // times gamma3 = 2: 0.075786510362113635264. The other three terms are unchanged.
  Scenario<double> sc = hand_worked();
  sc.controller.repulsive.use_obstacle_speed = false;
  const Simulator<double> sim(sc);
  const LyapunovTerms<double> v = sim.lyapunov();
  check_value("kinetic", v.kinetic, kKinetic);
  check_value("consensus", v.consensus, kConsensus);
  check_value("repulsive", v.repulsive, 0.075786510362113635264);
  check_value("inter_uav", v.inter_uav, kInterUav);
}
