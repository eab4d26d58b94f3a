// One UAV's Controller<double>::step (algorithm A4, the diamond's parameters) with k graph
// neighbours and m obstacles, all inside d_omax. Two benchmarks:
//
//  * controller_step/A4/double/k:K/m:M: k messages and the same k UAVs sensed, every sensed UAV
//    linked (the first table of docs/performance.md, kept for comparison across versions). In a
//    swarm that is not what a UAV sees: it senses every UAV within 100 m, most of them unlinked.
//  * controller_step_sensed/A4/double/k:K/s:S/m:M: what a UAV in a swarm computes. k linked
//    neighbours (k messages), s >= k sensed UAVs of which only those k are linked (the other
//    s - k are sensed, unlinked: Eq. 22's repulsive branch only, with unlinked_weight and
//    unlinked_distance, evaluated when closer than 10 m), m obstacles. Sensed ids are sorted, as
//    the simulator passes them (index order), with the linked ones spread among them. The swarm
//    benchmark (iapf_swarm_bench, k = 4 nearest linked) measures ~27-33 sensed UAVs of which
//    ~15-18 % linked at its default density; s = 16 is the density of bench_simulator.cpp's N = M
//    world and issue 12's figure. The target row is k = 4, s = 16, m = 8.
//  * controller_step_sensed/A4/float/...: the same set-up rounded to float (a Cortex-M7's scalar;
//    4 lanes per SSE2 or NEON register in the field kernels).
//
// Geometry (seeded): the UAV at (0, 0, 100) m flying (3, -3, 0) m/s towards (450, -450, 100) m;
// linked neighbours 30-60 m away (inside d_umax = 100 m, outside d_umin = 5 m), each with
// a_ij = 2, d_uij = 40 m; unlinked sensed UAVs uniform in volume 6-100 m away (6 m: the swarm's
// minimum start spacing); obstacles cycle sphere (R 10 m), cylinder (R 10 m, H 200 m),
// hemisphere (R 100 m), each placed 4-18 m from the UAV (d_omin = 2 m < d <= d_omax = 20 m), one
// in four moving at 5 m/s. Set-up checks that every obstacle is in the repulsive branch, that no
// barrier is hit and that exactly the k messages are used, so the measured step runs the full
// Eq. 27 sum.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <iapf/controller.hpp>
#include <type_traits>
#include <vector>

#include "bench_common.hpp"

namespace {

using iapf::Vec3;
using S = double;

template <class T>
struct StepInputOf {
  std::vector<iapf::NeighbourMessage<T>> messages;
  std::vector<iapf::SensedUav<T>> sensed;
  std::vector<iapf::Obstacle<T>> obstacles;
  iapf::UavSetup<T> setup;
  iapf::AgentState<T> self;
};
using StepInput = StepInputOf<S>;

/// The same input in float (what a Cortex-M7 or a float build computes with): every quantity
/// rounded from the double set-up, so both benchmarks see the same geometry.
StepInputOf<float> to_float(const StepInput& s) {
  const auto f = [](const Vec3<S>& v) -> Vec3<float> { return v.cast<float>(); };
  StepInputOf<float> out;
  for (const auto& m : s.messages) {
    iapf::NeighbourMessage<float> g;
    g.sender = m.sender;
    g.stamp = static_cast<float>(m.stamp);
    g.state = {f(m.state.position), f(m.state.velocity)};
    g.formation_offset = f(m.formation_offset);
    g.expected_velocity = f(m.expected_velocity);
    out.messages.push_back(g);
  }
  for (const auto& u : s.sensed)
    out.sensed.push_back({u.id, f(u.position), f(u.velocity), u.velocity_known});
  for (const auto& o : s.obstacles) {
    iapf::Obstacle<float> g;
    g.shape = o.shape;
    g.position = f(o.position);
    g.radius = static_cast<float>(o.radius);
    g.height = static_cast<float>(o.height);
    g.velocity = f(o.velocity);
    out.obstacles.push_back(g);
  }
  out.setup.id = s.setup.id;
  out.setup.target = f(s.setup.target);
  out.setup.formation_offset = f(s.setup.formation_offset);
  out.setup.expected_velocity = f(s.setup.expected_velocity);
  for (const auto& l : s.setup.links)
    out.setup.links.push_back(
        {l.neighbour, static_cast<float>(l.weight), static_cast<float>(l.expected_distance)});
  out.self = {f(s.self.position), f(s.self.velocity)};
  return out;
}

StepInput make_input(int k, int m) {
  StepInput s;
  s.self.position = Vec3<S>(0, 0, 100);
  s.self.velocity = Vec3<S>(3, -3, 0);
  s.setup.id = 1;
  s.setup.target = Vec3<S>(450, -450, 100);
  auto g =
      iapf_bench::rng(1000 + static_cast<std::uint64_t>(k) * 100 + static_cast<std::uint64_t>(m));
  std::uniform_real_distribution<S> angle(0, 2 * M_PI), tilt(-0.5, 0.5), dist(30, 60), od(4, 18);
  for (int j = 0; j < k; ++j) {
    const S a = angle(g), e = tilt(g), r = dist(g);
    const Vec3<S> p = s.self.position + r * Vec3<S>(std::cos(e) * std::cos(a),
                                                    std::cos(e) * std::sin(a), std::sin(e));
    const int id = j + 2;
    s.setup.links.push_back({id, S(2), S(40)});
    iapf::NeighbourMessage<S> msg;
    msg.sender = id;
    msg.stamp = 0;
    msg.state.position = p;
    msg.state.velocity = Vec3<S>(3, -3, 0.1 * j);
    msg.formation_offset = p - s.self.position;
    s.messages.push_back(msg);
    s.sensed.push_back({id, p});
  }
  const Vec3<S>& x = s.self.position;
  for (int o = 0; o < m; ++o) {
    iapf::Obstacle<S> ob;
    const S a = angle(g), d = od(g);
    const Vec3<S> h(std::cos(a), std::sin(a), 0);  // horizontal direction
    switch (o % 3) {
      case 0: {
        ob.shape = iapf::ObstacleShape::sphere;
        ob.radius = 10;
        const S e = tilt(g);
        ob.position =
            x + (ob.radius + d) * Vec3<S>(std::cos(e) * h.x(), std::cos(e) * h.y(), std::sin(e));
        break;
      }
      case 1:
        ob.shape = iapf::ObstacleShape::cylinder;
        ob.radius = 10;
        ob.height = 200;
        ob.position = Vec3<S>(x.x(), x.y(), 0) + (ob.radius + d) * h;
        break;
      default: {
        ob.shape = iapf::ObstacleShape::hemisphere;
        ob.radius = 100;
        const S c = ob.radius + d;  // |x - base centre|; x is 100 m above the base plane
        ob.position = Vec3<S>(x.x(), x.y(), 0) + std::sqrt(c * c - x.z() * x.z()) * h;
        break;
      }
    }
    if (o % 4 == 3) ob.velocity = Vec3<S>(-5, 0, 0);
    s.obstacles.push_back(ob);
  }
  return s;
}

/// The controller's input, viewing `s` (which must outlive it), at t = 0.
template <class T>
iapf::ControlInput<T> control_input(const StepInputOf<T>& s) {
  iapf::ControlInput<T> in;
  in.time = 0;
  in.self = s.self;
  in.messages = iapf::Span<const iapf::NeighbourMessage<T>>(s.messages.data(), s.messages.size());
  in.sensed_uavs = iapf::Span<const iapf::SensedUav<T>>(s.sensed.data(), s.sensed.size());
  in.obstacles = iapf::Span<const iapf::Obstacle<T>>(s.obstacles.data(), s.obstacles.size());
  return in;
}

/// Whether every obstacle is in Eq. 18's repulsive branch: d_omin < d <= d_omax.
template <class T>
bool in_repulsive_branch(const StepInputOf<T>& s, const iapf::ControllerParams<T>& params) {
  for (const auto& o : s.obstacles) {
    const T d = iapf::closest_surface_point(o, s.self.position).signed_distance;
    if (!(d > params.repulsive.d_min && d <= params.repulsive.d_max)) return false;
  }
  return true;
}

void controller_step(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const iapf::ControllerParams<S> params = iapf_bench::diamond_params<S>();
  const StepInput s = make_input(k, m);
  const iapf::Controller<S> controller(params, s.setup);
  if (!in_repulsive_branch(s, params)) {
    state.SkipWithError("set-up: an obstacle is outside the repulsive branch");
    return;
  }
  iapf::ControlInput<S> in = control_input(s);
  const iapf::ControlOutput<S> check = controller.step(in);
  if (check.barrier || check.repulsive.isZero() ||
      check.messages_used != static_cast<unsigned>(k)) {
    state.SkipWithError("set-up: barrier hit, no repulsion or messages ignored");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(in);
    auto out = controller.step(in);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(controller_step)
    ->Name("controller_step/A4/double")
    ->ArgNames({"k", "m"})
    ->ArgsProduct({{2, 4, 8, 16}, {1, 8, 64}});

/// make_input(k, m) plus s - k sensed UAVs that are not linked, all sensed ids sorted.
StepInput make_sensed_input(int k, int s_count, int m) {
  StepInput s = make_input(k, m);
  auto g = iapf_bench::rng(5000 + static_cast<std::uint64_t>(k) * 10000 +
                           static_cast<std::uint64_t>(s_count) * 100 +
                           static_cast<std::uint64_t>(m));
  // Ids: s distinct ids in [2, 10 * s + 10], sorted; k of them (spread at random) are the linked.
  std::vector<int> ids;
  std::uniform_int_distribution<int> pick(2, 10 * s_count + 10);
  while (static_cast<int>(ids.size()) < s_count) {
    const int id = pick(g);
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  std::vector<int> linked_ids = ids;
  std::shuffle(linked_ids.begin(), linked_ids.end(), g);
  linked_ids.resize(static_cast<std::size_t>(k));
  std::sort(linked_ids.begin(), linked_ids.end());
  // Re-label make_input's k linked UAVs (ids 2..k+1) with the chosen ids, in the same order.
  for (int j = 0; j < k; ++j) {
    s.setup.links[static_cast<std::size_t>(j)].neighbour = linked_ids[static_cast<std::size_t>(j)];
    s.messages[static_cast<std::size_t>(j)].sender = linked_ids[static_cast<std::size_t>(j)];
  }
  std::vector<iapf::SensedUav<S>> sensed;
  std::uniform_real_distribution<S> angle(0, 2 * M_PI), unit(0, 1);
  std::size_t next_linked = 0;
  for (int id : ids) {
    if (next_linked < linked_ids.size() && linked_ids[next_linked] == id) {
      sensed.push_back({id, s.messages[next_linked].state.position});
      ++next_linked;
      continue;
    }
    // Uniform in the shell 6-100 m: r^3 uniform; direction uniform on the sphere.
    const S r = std::cbrt(216 + unit(g) * (1e6 - 216));
    const S z = 2 * unit(g) - 1, a = angle(g), c = std::sqrt(1 - z * z);
    sensed.push_back({id, s.self.position + r * Vec3<S>(c * std::cos(a), c * std::sin(a), z)});
  }
  s.sensed = sensed;
  return s;
}

/// controller_step_sensed in scalar T: the double set-up, or the same rounded to float.
template <class T>
void controller_step_sensed_of(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const int s_count = static_cast<int>(state.range(1));
  const int m = static_cast<int>(state.range(2));
  if (s_count < k) {
    state.SkipWithError("set-up: s < k (the linked neighbours are among the sensed)");
    return;
  }
  const iapf::ControllerParams<T> params = iapf_bench::diamond_params<T>();
  StepInputOf<T> s;
  if constexpr (std::is_same_v<T, float>) {
    s = to_float(make_sensed_input(k, s_count, m));
  } else {
    s = make_sensed_input(k, s_count, m);
  }
  const iapf::Controller<T> controller(params, s.setup);
  if (!in_repulsive_branch(s, params)) {
    state.SkipWithError("set-up: an obstacle is outside the repulsive branch");
    return;
  }
  for (const auto& u : s.sensed) {
    const T d = (u.position - s.self.position).norm();
    if (!(d > params.inter_uav.d_min && d <= params.inter_uav.d_max)) {
      state.SkipWithError("set-up: a sensed UAV is inside d_umin or beyond d_umax");
      return;
    }
  }
  iapf::ControlInput<T> in = control_input(s);
  const iapf::ControlOutput<T> check = controller.step(in);
  if (check.barrier || check.repulsive.isZero() ||
      check.messages_used != static_cast<unsigned>(k) || check.messages_ignored != 0) {
    state.SkipWithError("set-up: barrier hit, no repulsion or messages not all used");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(in);
    auto out = controller.step(in);
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["sensed"] = static_cast<double>(s_count);
  state.counters["linked"] = static_cast<double>(k);
}

// k linked among s sensed; the target row is k = 4, s = 16, m = 8. s = 32: the swarm benchmark's
// default density (one UAV per (50 m)^3: ~27-33 sensed).
BENCHMARK(controller_step_sensed_of<double>)
    ->Name("controller_step_sensed/A4/double")
    ->ArgNames({"k", "s", "m"})
    ->ArgsProduct({{2, 4, 8}, {16, 32}, {1, 8, 64}});
// The same in float: the Cortex-M7's scalar, and 4 lanes per SSE2 / NEON register.
BENCHMARK(controller_step_sensed_of<float>)
    ->Name("controller_step_sensed/A4/float")
    ->ArgNames({"k", "s", "m"})
    ->ArgsProduct({{2, 4, 8}, {16, 32}, {1, 8, 64}});

}  // namespace
