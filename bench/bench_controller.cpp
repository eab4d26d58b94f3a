// One UAV's Controller<double>::step (algorithm A4, the diamond's parameters) with k graph
// neighbours (k messages and the same k UAVs sensed) and m obstacles, all inside d_omax.
//
// Geometry (seeded): the UAV at (0, 0, 100) m flying (3, -3, 0) m/s towards (450, -450, 100) m;
// neighbours 30-60 m away (inside d_umax = 100 m, outside d_umin = 5 m), each linked with
// a_ij = 2, d_uij = 40 m; obstacles cycle sphere (R 10 m), cylinder (R 10 m, H 200 m),
// hemisphere (R 100 m), each placed 4-18 m from the UAV (d_omin = 2 m < d <= d_omax = 20 m), one
// in four moving at 5 m/s. Set-up checks that every obstacle is in the repulsive branch and that
// no barrier is hit, so the measured step runs the full Eq. 27 sum.
#include <benchmark/benchmark.h>

#include <cmath>
#include <iapf/controller.hpp>
#include <vector>

#include "bench_common.hpp"

namespace {

using iapf::Vec3;
using S = double;

struct StepInput {
  std::vector<iapf::NeighbourMessage<S>> messages;
  std::vector<iapf::SensedUav<S>> sensed;
  std::vector<iapf::Obstacle<S>> obstacles;
  iapf::UavSetup<S> setup;
  iapf::AgentState<S> self;
};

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

void controller_step(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const iapf::ControllerParams<S> params = iapf_bench::diamond_params<S>();
  const StepInput s = make_input(k, m);
  const iapf::Controller<S> controller(params, s.setup);
  for (const auto& o : s.obstacles) {
    const S d = iapf::closest_surface_point(o, s.self.position).signed_distance;
    if (!(d > params.repulsive.d_min && d <= params.repulsive.d_max)) {
      state.SkipWithError("set-up: an obstacle is outside the repulsive branch");
      return;
    }
  }
  iapf::ControlInput<S> in;
  in.time = 0;
  in.self = s.self;
  in.messages = iapf::Span<const iapf::NeighbourMessage<S>>(s.messages.data(), s.messages.size());
  in.sensed_uavs = iapf::Span<const iapf::SensedUav<S>>(s.sensed.data(), s.sensed.size());
  in.obstacles = iapf::Span<const iapf::Obstacle<S>>(s.obstacles.data(), s.obstacles.size());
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

}  // namespace
