// Proof that a simulator step allocates nothing after set-up (STYLE habit 3): Eigen's run-time
// malloc check (EIGEN_RUNTIME_NO_MALLOC) plus a global counting operator new, both from
// counting_allocator.hpp. The controller alone (iapf::core, Eigen only) has its own proof,
// no_alloc_core.cpp, which also builds for the ARM targets. Its own executable, because
// EIGEN_RUNTIME_NO_MALLOC must be defined in every translation unit that includes Eigen, and a
// replaced operator new is global to the program.
#if defined(NDEBUG)
#error "no_alloc.cpp must be built with assertions on (-UNDEBUG): Eigen's EIGEN_RUNTIME_NO_MALLOC check is an eigen_assert, which NDEBUG removes, and Eigen's std::malloc is invisible to the counting operator new, so with NDEBUG this proof would pass without checking Eigen"
#endif
#include "counting_allocator.hpp"  // first: defines EIGEN_RUNTIME_NO_MALLOC before Eigen

#include <cstdint>
#include <cstdio>

#include "iapf/all.hpp"

using iapf_test::g_news;

namespace {

template <class S>
iapf::Scenario<S> diamond() {
  using iapf::Vec3;
  iapf::Scenario<S> sc;
  const Vec3<S> start[4] = {
      {20, 480, S(129.6)}, {S(5.9), S(465.9), 95}, {S(34.1), S(494.1), 95}, {20, 480, S(60.4)}};
  const Vec3<S> offset[4] = {{0, 0, S(34.641016)},
                             {S(-14.142136), S(-14.142136), 0},
                             {S(14.142136), S(14.142136), 0},
                             {0, 0, S(-34.641016)}};
  for (int k = 0; k < 4; ++k) {
    iapf::UavSpec<S> u;
    u.start.position = start[k];
    u.start.velocity = {S(3.5), S(-3.5), 0};
    u.target = start[k] + Vec3<S>(450, -450, 0);
    u.formation_offset = offset[k];
    sc.uavs.push_back(u);
  }
  iapf::MatrixX<S> a(4, 4);
  a << 0, 2, 2, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 2, 2, 0;
  sc.edges = iapf::edges_from_adjacency(a);  // every a_ij > 0, as graph.adjacency is loaded
  sc.undirected = false;
  const auto add = [&](iapf::ObstacleShape shape, Vec3<S> p, S r, S h) {
    iapf::ObstacleTrack<S> t;
    t.body.shape = shape;
    t.body.position = p;
    t.body.radius = r;
    t.body.height = h;
    sc.obstacles.push_back(t);
  };
  add(iapf::ObstacleShape::cylinder, {50, 382, 0}, 15, 200);
  add(iapf::ObstacleShape::hemisphere, {350, 50, 0}, 40, 1);
  add(iapf::ObstacleShape::sphere, {135, 365, 95}, 20, 1);
  add(iapf::ObstacleShape::sphere, {120, 420, 95}, 10, 1);  // near the start: fields active
  sc.obstacles.back().moving = true;
  sc.obstacles.back().end = {25, 120, 95};
  sc.obstacles.back().speed = 5;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 20;
  sc.controller.inter_uav.d_min = 5;
  sc.controller.inter_uav.inner_region = iapf::InnerRegion::barrier;
  sc.controller.unlinked_weight = 1;
  sc.controller.scales.length_unit = 10;
  sc.controller.velocity_damping = 1;
  return sc;
}

/// A swarm big enough for many parallel work items: 300 UAVs on a 20 m lattice (a ring graph)
/// flying through 150 obstacles, a third of them moving.
template <class S>
iapf::Scenario<S> swarm() {
  using iapf::Vec3;
  iapf::Scenario<S> sc = diamond<S>();
  sc.uavs.clear();
  sc.obstacles.clear();
  const int n = 300;
  for (int k = 0; k < n; ++k) {
    iapf::UavSpec<S> u;
    u.start.position = {S(20 * (k % 10)), S(20 * ((k / 10) % 10)), S(30 + 20 * (k / 100))};
    u.start.velocity = {S(2), S(1), 0};
    u.target = u.start.position + Vec3<S>(400, 200, 60);  // above every obstacle
    u.formation_offset = u.start.position;
    sc.uavs.push_back(u);
  }
  sc.edges.clear();
  sc.undirected = true;
  for (int k = 0; k < n; ++k)
    sc.edges.push_back({std::size_t(k), std::size_t((k + 1) % n), S(1), std::nullopt});
  for (int o = 0; o < 150; ++o) {
    iapf::ObstacleTrack<S> t;
    t.body.shape = static_cast<iapf::ObstacleShape>(o % 3);
    t.body.radius = 4;
    t.body.height = 80;
    t.body.position = {S(250 + 30 * (o % 10)), S(125 + 30 * (o / 10)), S(o % 3 == 0 ? 55 : 0)};
    if (o % 3 == 0) {
      t.moving = true;
      t.end = t.body.position + Vec3<S>(-200, -100, 0);
      t.speed = 4;
    }
    sc.obstacles.push_back(t);
  }
  sc.safety_distance = 2;
  return sc;
}

/// The link (30 % loss in bursts of mean length 3, 0.2 s delay, 10 Hz broadcast), with
/// jitter, a range, sensing noise and an acceleration lag: every addition's step code runs.
template <class S>
iapf::Scenario<S> lossy(iapf::Scenario<S> sc) {
  sc.communication.period = S(0.1);
  sc.communication.delay = S(0.2);
  sc.communication.jitter = S(0.05);
  sc.communication.loss = S(0.3);
  sc.communication.burst_length = S(3);
  sc.communication.range = S(300);
  sc.communication.seed = 5;
  sc.sensing_noise.position = S(0.1);
  sc.sensing_noise.velocity = S(0.05);
  sc.dynamics.acceleration_lag = S(0.2);
  sc.controller.message_timeout = S(1);
  sc.controller.extrapolate_messages = true;
  return sc;
}

/// The broadphase grids even for the 12 bodies of the diamond (which alone would be scanned in
/// full, SimulatorOptions::broadphase_min_bodies): both paths must be proven.
iapf::SimulatorOptions grids() {
  iapf::SimulatorOptions o;
  o.broadphase_min_bodies = 0;
  return o;
}

template <class S>
bool check(const char* name, iapf::Scenario<S> sc, iapf::DistanceBackend backend,
           iapf::SurfacePointRule rule, iapf::Algorithm algorithm,
           iapf::SimulatorOptions options = grids(), int steps = 2000) {
  sc.distance_backend = backend;
  sc.controller.surface_point = rule;
  sc.controller.algorithm = algorithm;
  iapf::Simulator<S> sim(sc, options);  // set-up may allocate
  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  long repulsive_steps = 0;
  for (int k = 0; k < steps; ++k) {  // the diamond: 100 s, past the obstacles
    sim.step();
    for (const auto& out : sim.outputs()) repulsive_steps += out.repulsive.isZero() ? 0 : 1;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  if (!sc.communication.ideal()) {  // the radio really lost and delayed messages
    std::uint64_t lost = 0, delivered = 0;
    for (std::size_t e = 0; e < sim.links().links(); ++e) {
      lost += sim.links().statistics(e).lost;
      delivered += sim.links().statistics(e).delivered;
    }
    if (lost == 0 || delivered == 0) {
      std::printf("%s: the lossy link lost %llu and delivered %llu messages\n", name,
                  static_cast<unsigned long long>(lost), static_cast<unsigned long long>(delivered));
      return false;
    }
  }
  if (repulsive_steps == 0) {
    std::printf("%s: no obstacle was ever in range: the run does not exercise the fields\n", name);
    return false;
  }
  const long allocations = g_news.load() - before;
  std::printf("%-52s %s, %u thread(s), %s: %ld allocations in %d simulator steps\n", name,
              iapf::to_string(algorithm), sim.threads(),
              sim.uses_broadphase() ? "broadphase" : "all pairs", allocations, steps);
  return allocations == 0 && sim.step_count() == static_cast<std::size_t>(steps);
}

}  // namespace

int main() {
  bool ok = true;
  for (auto a : {iapf::Algorithm::classic_apf, iapf::Algorithm::iapf, iapf::Algorithm::ref27,
                 iapf::Algorithm::iapf_consensus, iapf::Algorithm::robust,
                 iapf::Algorithm::ref27_static_repulsion}) {
    ok &=
        check<double>("diamond, double, closed form, closest point", diamond<double>(),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point, a);
    ok &=
        check<float>("diamond, float, closed form, closest point", diamond<float>(),
                     iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point, a);
  }
  ok &= check<double>("diamond, double, FCL, closest point", diamond<double>(),
                      iapf::DistanceBackend::fcl, iapf::SurfacePointRule::closest_point,
                      iapf::Algorithm::iapf_consensus);
  ok &= check<double>("diamond, double, closed form, centre line", diamond<double>(),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::centre_line,
                      iapf::Algorithm::iapf_consensus);
  // All pairs (no broadphase). One thread: with 4 UAVs the pool would stay idle anyway (it runs
  // only with >= 2 chunks of 64 UAVs); the threaded proofs are the 300-UAV swarms below.
  ok &= check<double>("diamond, all pairs", diamond<double>(),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                      iapf::Algorithm::iapf_consensus, {1, false});
  // The default options: the diamond is small enough to be scanned in full.
  ok &= check<double>("diamond, default options", diamond<double>(),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                      iapf::Algorithm::iapf_consensus, iapf::SimulatorOptions{});
  // 300 UAVs: 5 parallel work items per pass, so the thread pool really dispatches. 400 steps
  // (20 s) take the swarm into the obstacle field and keep the run short under ASan.
  constexpr int kSwarmSteps = 400;
  for (unsigned threads : {1u, 3u})
    ok &= check<double>("swarm of 300, double, closed form", swarm<double>(),
                        iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                        iapf::Algorithm::iapf_consensus, {threads, true}, kSwarmSteps);
  ok &= check<float>("swarm of 300, float, closed form, 2 threads", swarm<float>(),
                     iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                     iapf::Algorithm::iapf_consensus, {2, true}, kSwarmSteps);
  // Lossy, delayed, noisy, lagged (communication.hpp, sensing.hpp, the lag of dynamics.hpp).
  ok &= check<double>("diamond, double, lossy delayed link", lossy(diamond<double>()),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                      iapf::Algorithm::iapf_consensus);
  ok &= check<float>("diamond, float, lossy delayed link", lossy(diamond<float>()),
                     iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                     iapf::Algorithm::iapf_consensus);
  ok &= check<double>("swarm of 300, double, lossy delayed link, 2 threads", lossy(swarm<double>()),
                      iapf::DistanceBackend::closed_form, iapf::SurfacePointRule::closest_point,
                      iapf::Algorithm::iapf_consensus, {2, true}, kSwarmSteps);
  // The counter itself must see allocations, or the check above proves nothing.
  ok &= iapf_test::counter_is_live();
  std::printf(ok ? "no allocation in any step\n" : "FAILED\n");
  return ok ? 0 : 1;
}
