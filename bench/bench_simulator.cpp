// A full Simulator<double>::step() for N UAVs and M obstacles: integration, obstacle motion, every
// UAV's control (with the broadphase: only the obstacles within d_omax and the UAVs within sensing
// range; without it, all of them), the proximity queries and the run metrics. Wall time (threads
// run in parallel), median and worst of the repetitions.
//
// Constant density: one body (UAV or obstacle) per (50 m)^3, i.e. the world is a cube of side
// L = 50 m * cbrt(N + M), UAVs and obstacles seeded uniformly in it. Obstacles cycle sphere (R 5
// m), vertical cylinder (R 5 m, H = L, on the ground), hemisphere (R 10 m, on the ground); one in
// eight is a sphere moving at 5 m/s. UAVs start >= 6 m apart; start and target (200 m along +x) are
// >= 5 m from every obstacle surface. Each UAV is linked to its ring neighbours i +- 1, i +- 2
// (a_ij = 2, d_uij = the start distance; given as edges); the diamond's controller (A4) and
// dynamics (dt 0.05 s, v_max 10 m/s). Arguments: N, M, threads (1, or 2 = both cores here) and
// broadphase (1: UAV and obstacle column grids, 0: the all-pairs reference, O(N^2 + N M)). One
// iteration = one step of N UAVs, so agent-steps/s = N / wall time per iteration (bench_report.py).
// metrics: 1 = formation metrics on (the CLI's default: every obstacle's closest approach is
// tracked, O(M) per step), 0 = off.
//
// Kept for comparison with the earlier figures of docs/performance.md §3. For throughput claims
// use iapf_swarm_bench (swarm_bench.cpp, scripts/bench-swarm.sh): this world halves the UAV
// density as M grows, its ring graph links UAVs that are almost never within sensing range of
// each other, and its repetitions keep stepping one simulator (issue 12).
#include <benchmark/benchmark.h>

#include <cmath>
#include <exception>
#include <iapf/sim/simulator.hpp>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace {

using iapf::Vec3;
using S = double;

constexpr S kCell = 50;  // [m] side of the cube each body gets: density 1 / 125 000 m^3

iapf::Scenario<S> make_scenario(std::size_t n, std::size_t m, bool metrics = true) {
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

  // Starts >= 6 m apart; start and target >= 5 m from every obstacle surface (checked against
  // the obstacles near each point only: the set-up of N = M = 10000 would otherwise take minutes).
  std::vector<iapf::Obstacle<S>> at0(m);
  for (std::size_t o = 0; o < m; ++o) at0[o] = sc.obstacles[o].at(0);
  iapf::BoxGrid<S> tree;
  tree.reserve(m);
  tree.build(
      m,
      [&](std::size_t o) {
        iapf::Box3<S> b = iapf::bounding_box(at0[o]);
        if (sc.obstacles[o].moving) b.extend(iapf::bounding_box(sc.obstacles[o].at(1e9)));
        return b;  // a moving sphere's box also covers its end point
      },
      S(50));
  const auto clear = [&](const Vec3<S>& p) {
    bool ok = true;
    tree.for_each_within(p, 5, [&](std::size_t o) {
      ok = ok && iapf::closest_surface_point(at0[o], p).signed_distance > 5 &&
           iapf::closest_surface_point(sc.obstacles[o].body, p).signed_distance > 5;
    });
    return ok;
  };
  std::vector<Vec3<S>> starts;
  iapf::PointGrid<S> grid;
  grid.reserve(n);
  while (starts.size() < n) {
    const Vec3<S> p(u(g), u(g), 10 + u(g));
    if (starts.size() % 256 == 0)  // refresh the grid of accepted starts now and then
      grid.build(
          starts.size(), [&](std::size_t i) -> const Vec3<S>& { return starts[i]; }, 50);
    bool ok = clear(p) && clear(p + Vec3<S>(200, 0, 0));
    grid.for_each_in_box(iapf::Box3<S>::around(p, 6),
                         [&](std::size_t, const Vec3<S>& q) { ok = ok && (p - q).norm() >= 6; });
    for (std::size_t k = starts.size() - starts.size() % 256; ok && k < starts.size(); ++k)
      ok = (p - starts[k]).norm() >= 6;  // the ones accepted since the last refresh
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
  // The ring graph as edges (each undirected link once): a dense 10 000 x 10 000 matrix would
  // cost 800 MB and seconds of set-up. Same graph, same run as the matrix form (tested).
  std::set<std::pair<std::size_t, std::size_t>> links;
  if (n > 1)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t s : {1, 2}) {
        const std::size_t j = (i + s) % n;
        if (j != i) links.insert({i < j ? i : j, i < j ? j : i});
      }
  for (const auto& [i, j] : links) sc.edges.push_back({i, j, S(2), std::nullopt});
  return sc;
}

void simulator_step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto m = static_cast<std::size_t>(state.range(1));
  iapf::SimulatorOptions options;
  options.threads = static_cast<unsigned>(state.range(2));
  options.broadphase = state.range(3) != 0;
  const bool metrics = state.range(4) != 0;
  // One simulator per benchmark, kept across its repetitions (set-up of N = M = 10000 takes
  // seconds): each repetition goes on stepping the same run.
  static std::unique_ptr<iapf::Simulator<S>> sim;
  static std::string key;
  const std::string name = std::to_string(n) + "/" + std::to_string(m) + "/" +
                           std::to_string(options.threads) + "/" + std::to_string(state.range(3)) +
                           "/" + std::to_string(state.range(4));
  if (key != name) {
    sim.reset();
    key.clear();
    try {
      sim = std::make_unique<iapf::Simulator<S>>(make_scenario(n, m, metrics), options);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    key = name;
    for (int k = 0; k < 3; ++k) sim->step();  // warm caches and the thread pool
  }
  for (auto _ : state) {
    sim->step();
    benchmark::DoNotOptimize(sim->outputs().data());
  }
  state.counters["agent_steps"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kDefaults);
  state.counters["threads_used"] = sim->threads();
  state.counters["side_m"] = kCell * std::cbrt(static_cast<double>(n + m));
}

// Broadphase, 1 and 2 threads, over the grid of sizes; the all-pairs reference where it
// finishes in reasonable time, to show what the broadphase buys.
BENCHMARK(simulator_step)
    ->Name("simulator_step/double")
    ->ArgNames({"N", "M", "threads", "broadphase", "metrics"})
    ->ArgsProduct({{4, 100, 1000, 10000}, {8, 1000, 10000}, {1, 2}, {1}, {1}})
    ->ArgsProduct({{4, 100, 1000, 10000}, {8, 1000, 10000}, {1}, {1}, {0}})
    ->ArgsProduct({{100, 1000}, {8, 1000}, {1}, {0}, {1}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
