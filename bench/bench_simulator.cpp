// A full Simulator<double>::step() for N UAVs and M obstacles, single thread, as the simulator is
// today: every UAV checks every other UAV (sensing) and every obstacle (controller), and the run
// statistics / formation metrics scan all pairs and all UAV-obstacle pairs every step. So the cost
// is O(N^2 + N M) per step; this measures it (broadphase is not implemented).
//
// Constant density: one body (UAV or obstacle) per (50 m)^3, i.e. the world is a cube of side
// L = 50 m * cbrt(N + M), UAVs and obstacles seeded uniformly in it. Obstacles cycle sphere (R 5
// m), vertical cylinder (R 5 m, H = L, on the ground), hemisphere (R 10 m, on the ground); one in
// eight is a sphere moving at 5 m/s. UAVs start >= 6 m apart; start and target (200 m along +x) are
// >= 5 m from every obstacle surface. Each UAV is linked to its ring neighbours i +- 1, i +- 2
// (a_ij = 2, d_uij = the start distance); the diamond's controller (A4) and dynamics (dt 0.05 s,
// v_max 10 m/s).
// Counter agent_steps_per_s = N * steps / CPU second. Argument metrics = 0 switches the formation
// metrics off (MetricParams::enabled), leaving the minimal run statistics (still O(N^2 + N M)).
#include <benchmark/benchmark.h>

#include <cmath>
#include <exception>
#include <iapf/simulator.hpp>
#include <memory>
#include <vector>

#include "bench_common.hpp"

namespace {

using iapf::Vec3;
using S = double;

constexpr S kCell = 50;  // [m] side of the cube each body gets: density 1 / 125 000 m^3

iapf::Scenario<S> make_scenario(std::size_t n, std::size_t m, bool metrics) {
  iapf::Scenario<S> sc;
  sc.name = "bench";
  sc.controller = iapf_bench::diamond_params<S>();
  sc.dynamics.max_speed = 10;
  sc.dt = 0.05;
  sc.duration = 1e9;
  sc.safety_distance = 2;
  sc.stop.when_all_arrived = false;
  sc.metrics.enabled = metrics;
  const S L = kCell * std::cbrt(static_cast<S>(n + m));
  auto g = iapf_bench::rng(7 * n + m);
  std::uniform_real_distribution<S> u(0, L);

  for (std::size_t o = 0; o < m; ++o) {
    iapf::ObstacleTrack<S> t;
    switch (o % 3) {
      case 0:
        t.body.shape = iapf::ObstacleShape::sphere;
        t.body.radius = 5;
        t.body.position = Vec3<S>(u(g), u(g), u(g));
        break;
      case 1:
        t.body.shape = iapf::ObstacleShape::cylinder;
        t.body.radius = 5;
        t.body.height = L;
        t.body.position = Vec3<S>(u(g), u(g), 0);
        break;
      default:
        t.body.shape = iapf::ObstacleShape::hemisphere;
        t.body.radius = 10;
        t.body.position = Vec3<S>(u(g), u(g), 0);
        break;
    }
    if (o % 8 == 0 && t.body.shape == iapf::ObstacleShape::sphere) {
      t.moving = true;
      t.end = t.body.position + Vec3<S>(-100, 100, 0);
      t.speed = 5;
    }
    sc.obstacles.push_back(t);
  }

  std::vector<Vec3<S>> starts;
  while (starts.size() < n) {
    const Vec3<S> p(u(g), u(g), 10 + u(g));
    bool ok = true;
    for (const auto& q : starts) ok = ok && (p - q).norm() >= 6;
    const Vec3<S> target = p + Vec3<S>(200, 0, 0);
    for (const auto& t : sc.obstacles)  // start and target clear of every obstacle
      ok = ok && iapf::closest_surface_point(t.at(0), p).signed_distance > 5 &&
           iapf::closest_surface_point(t.body, target).signed_distance > 5;
    if (ok) starts.push_back(p);
  }
  Vec3<S> centroid = Vec3<S>::Zero();
  for (const auto& p : starts) centroid += p / static_cast<S>(n);
  for (const auto& p : starts) {
    iapf::UavSpec<S> spec;
    spec.start.position = p;
    spec.start.velocity = Vec3<S>(1, 0, 0);
    spec.formation_offset = p - centroid;
    spec.target = p + Vec3<S>(200, 0, 0);
    sc.uavs.push_back(spec);
  }
  const auto ni = static_cast<Eigen::Index>(n);
  sc.adjacency = iapf::MatrixX<S>::Zero(ni, ni);
  if (n > 1)
    for (Eigen::Index i = 0; i < ni; ++i)
      for (Eigen::Index s : {1, 2}) {
        const Eigen::Index j = (i + s) % ni;
        if (j == i) continue;
        sc.adjacency(i, j) = 2;
        sc.adjacency(j, i) = 2;
      }
  return sc;
}

void simulator_step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto m = static_cast<std::size_t>(state.range(1));
  std::unique_ptr<iapf::Simulator<S>> owner;
  try {
    owner = std::make_unique<iapf::Simulator<S>>(make_scenario(n, m, state.range(2) != 0));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  iapf::Simulator<S>& sim = *owner;
  for (auto _ : state) {
    sim.step();
    benchmark::DoNotOptimize(sim.outputs().data());
  }
  state.counters["agent_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["side_m"] = kCell * std::cbrt(static_cast<double>(n + m));
}

BENCHMARK(simulator_step)
    ->Name("simulator_step/double/1thread")
    ->ArgNames({"N", "M", "metrics"})
    ->ArgsProduct({{4, 100, 1000}, {8, 1000}, {1, 0}})
    ->Args({2000, 2000, 1})  // scaling point for the N = M = 10000 extrapolation
    ->Args({2000, 2000, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
