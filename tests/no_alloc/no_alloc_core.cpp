// Proof that Controller::step() allocates nothing (STYLE habit 3), for the core alone: this
// program includes only iapf/iapf.hpp (iapf::core, Eigen only), so it also builds and runs for
// the ARM targets (tests/arm/, scripts/test-arm.sh). The simulator's proof is no_alloc.cpp.
//
// What is counted: every global operator new (counting_allocator.hpp) and, through
// EIGEN_RUNTIME_NO_MALLOC, every Eigen heap allocation (an eigen_assert: it aborts the program).
// Construction allocates (links, validation) and is outside the counted regions.
//
// Inputs: the paper's diamond (§5.1), four Controllers flying 60 s through its obstacles plus a
// moving sphere near the start, for both scalars, all four algorithms and both surface-point
// rules; then single steps with the branches a flight rarely takes: more than one batch of
// obstacles and of linked UAVs in range (batch flushes), unlinked sensed UAVs, barrier regions,
// stale, unknown, non-finite, duplicate and future messages, a non-finite clock, extrapolated
// messages, invalid obstacles, a non-finite own state.
#if defined(NDEBUG)
#error "no_alloc_core.cpp must be built with assertions on (-UNDEBUG): Eigen's EIGEN_RUNTIME_NO_MALLOC check is an eigen_assert, which NDEBUG removes, and Eigen's std::malloc is invisible to the counting operator new, so with NDEBUG this proof would pass without checking Eigen"
#endif
#include "counting_allocator.hpp"  // first: defines EIGEN_RUNTIME_NO_MALLOC before Eigen

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "iapf/iapf.hpp"

namespace {

using iapf::Algorithm;
using iapf::SurfacePointRule;
using iapf::Vec3;

template <class S>
iapf::ControllerParams<S> diamond_params(Algorithm a, SurfacePointRule rule) {
  iapf::ControllerParams<S> p;  // §5.1 and the shipped scenarios' deviations (docs/model.md)
  p.algorithm = a;
  p.surface_point = rule;
  p.repulsive.d_min = S(2);
  p.repulsive.d_max = S(20);
  p.inter_uav.d_min = S(5);
  p.inter_uav.inner_region = iapf::InnerRegion::barrier;
  p.unlinked_weight = S(1);
  p.scales.length_unit = S(10);
  p.velocity_damping = S(1);
  p.message_timeout = S(0.5);
  return p;
}

struct Counts {
  long allocations = 0;
  long steps = 0;
  long repulsive = 0;  // steps with an obstacle force: the run exercised the fields
  long inter_uav = 0;
  long consensus = 0;
  long barrier = 0;
};

/// The four UAVs of the diamond, each with its own Controller, flying `steps` steps of 50 ms.
template <class S>
Counts fly_diamond(Algorithm a, SurfacePointRule rule, int steps) {
  constexpr int n = 4;
  const Vec3<S> start[n] = {
      {20, 480, S(129.6)}, {S(5.9), S(465.9), 95}, {S(34.1), S(494.1), 95}, {20, 480, S(60.4)}};
  const Vec3<S> offset[n] = {{0, 0, S(34.641016)},
                             {S(-14.142136), S(-14.142136), 0},
                             {S(14.142136), S(14.142136), 0},
                             {0, 0, S(-34.641016)}};
  const int links[n][2] = {{2, 3}, {1, 4}, {1, 4}, {2, 3}};  // ids from 1, a_ij = 2, d_uij = 40 m
  std::vector<iapf::Controller<S>> uav;
  for (int i = 0; i < n; ++i) {
    iapf::UavSetup<S> u;
    u.id = i + 1;
    u.target = start[i] + Vec3<S>(450, -450, 0);
    u.formation_offset = offset[i];
    u.links = {{links[i][0], S(2), S(40)}, {links[i][1], S(2), S(40)}};
    uav.emplace_back(diamond_params<S>(a, rule), u);
  }
  std::array<iapf::Obstacle<S>, 4> obstacles{};
  obstacles[0].shape = iapf::ObstacleShape::cylinder;
  obstacles[0].position = {50, 382, 0};
  obstacles[0].radius = 15;
  obstacles[0].height = 200;
  obstacles[1].shape = iapf::ObstacleShape::hemisphere;
  obstacles[1].position = {350, 50, 0};
  obstacles[1].radius = 40;
  obstacles[2].shape = iapf::ObstacleShape::sphere;
  obstacles[2].position = {135, 365, 95};
  obstacles[2].radius = 20;
  obstacles[3].shape = iapf::ObstacleShape::sphere;  // moving, near the start: fields active
  obstacles[3].position = {120, 420, 95};
  obstacles[3].radius = 10;
  obstacles[3].velocity = {S(-2), S(-4), 0};
  std::array<iapf::AgentState<S>, n> state{};
  for (int i = 0; i < n; ++i) {
    state[i].position = start[i];
    state[i].velocity = {S(3.5), S(-3.5), 0};
  }
  // Caller-owned buffers, sized once: what flight software would do.
  std::array<std::array<iapf::NeighbourMessage<S>, 2>, n> inbox{};
  std::array<std::array<iapf::SensedUav<S>, n - 1>, n> sensed{};
  std::array<Vec3<S>, n> u{};
  const iapf::DynamicsParams<S> dynamics{S(10)};
  const S dt = S(0.05);
  Counts c;
  c.allocations = iapf_test::allocations_during([&] {
    for (int k = 0; k < steps; ++k) {
      const S t = S(k) * dt;
      for (int i = 0; i < n; ++i) {
        for (int m = 0; m < 2; ++m) {
          const int j = links[i][m] - 1;
          auto& msg = inbox[i][m];
          msg.sender = j + 1;
          msg.stamp = t;
          msg.state = state[j];
          msg.formation_offset = offset[j];
        }
        int s = 0;
        for (int j = 0; j < n; ++j)
          if (j != i) sensed[i][s++] = {j + 1, state[j].position};
        iapf::ControlInput<S> in;
        in.time = t;
        in.self = state[i];
        in.messages = inbox[i];
        in.sensed_uavs = sensed[i];
        in.obstacles = obstacles;
        const iapf::ControlOutput<S> out = uav[i].step(in);
        u[i] = out.acceleration;
        c.repulsive += out.repulsive.isZero() ? 0 : 1;
        c.inter_uav += out.inter_uav.isZero() ? 0 : 1;
        c.consensus += out.consensus.isZero() ? 0 : 1;
        c.barrier += out.barrier ? 1 : 0;
        ++c.steps;
      }
      for (int i = 0; i < n; ++i) state[i] = iapf::integrate(state[i], u[i], dt, dynamics);
      obstacles[3].position += obstacles[3].velocity * dt;
    }
  });
  return c;
}

/// Single steps through the rarely taken branches, for one controller with 24 links.
template <class S>
Counts edge_cases(Algorithm a, SurfacePointRule rule) {
  constexpr int kLinks = 24;  // > 16: the linked UAVs fill a batch (PairBatch<S, 16>) and flush
  iapf::UavSetup<S> me;
  me.id = 1;
  me.target = {400, 0, 100};
  for (int j = 0; j < kLinks; ++j) me.links.push_back({j + 2, S(1), S(30)});
  const iapf::Controller<S> c(diamond_params<S>(a, rule), me);
  iapf::ControllerParams<S> ep = diamond_params<S>(a, rule);
  ep.extrapolate_messages = true;  // x + v (t - stamp) for the consensus term
  const iapf::Controller<S> extrapolating(ep, me);

  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  std::array<iapf::Obstacle<S>, 40> obstacles{};  // > 16 in range: ObstacleBatch<S, 16> flushes
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    auto& ob = obstacles[o];
    ob.shape = static_cast<iapf::ObstacleShape>(o % 3);
    ob.radius = S(3);
    ob.height = S(30);
    const S ang = S(0.157) * S(o);
    ob.position = {S(12) * std::cos(ang), S(12) * std::sin(ang), S(o % 3 == 1 ? 80 : 100)};
    ob.velocity = o % 2 ? Vec3<S>(1, 0, 0) : Vec3<S>::Zero();
  }
  obstacles[5].radius = -1;         // invalid: ignored
  obstacles[6].position.x() = nan;  // invalid: ignored
  obstacles[7].height = inf;        // invalid for a cylinder (o % 3 == 1)
  std::array<iapf::SensedUav<S>, 32> sensed{};
  for (std::size_t s = 0; s < sensed.size(); ++s) {
    const S ang = S(0.2) * S(s);
    // ids 2..33: 2..25 linked, 26..33 unlinked; one unidentified (-1), one self, one NaN
    sensed[s] = {int(s) + 2, Vec3<S>(S(8) * std::cos(ang), S(8) * std::sin(ang), S(101))};
  }
  sensed[29].id = -1;
  sensed[30].id = 1;
  sensed[31].position.y() = nan;
  std::array<iapf::NeighbourMessage<S>, 30> msgs{};
  for (std::size_t m = 0; m < msgs.size(); ++m) {
    msgs[m].sender = int(m) + 2;  // 26..31 unknown senders
    msgs[m].stamp = S(10);
    msgs[m].state.position = sensed[m].position;
    msgs[m].state.velocity = {S(1), S(0.5), 0};
  }
  msgs[3].stamp = S(1);                     // stale (timeout 0.5 s)
  msgs[4].state.velocity.z() = inf;         // not finite
  msgs[5].formation_offset.x() = nan;       // not finite
  std::swap(msgs[8], msgs[17]);             // out of id order: the binary search, not the hint
  msgs[9].sender = msgs[10].sender;         // two of one sender: the inbox's duplicate scan
  msgs[9].stamp = S(9.9);
  msgs[11].stamp = S(10.5);                 // stamped in the future (inbox.hpp)

  iapf::ControlInput<S> in;
  in.time = S(10);
  in.self.position = {0, 0, 100};
  in.self.velocity = {S(2), S(-1), S(0.5)};
  in.obstacles = obstacles;
  in.sensed_uavs = sensed;
  in.messages = msgs;

  Counts n;
  n.allocations = iapf_test::allocations_during([&] {
    const auto tally = [&](const iapf::ControlOutput<S>& out) {
      n.repulsive += out.repulsive.isZero() ? 0 : 1;
      n.inter_uav += out.inter_uav.isZero() ? 0 : 1;
      n.consensus += out.consensus.isZero() ? 0 : 1;
      n.barrier += out.barrier ? 1 : 0;
      ++n.steps;
    };
    tally(c.step(in));  // everything in range at once
    iapf::ControlInput<S> b = in;  // inside obstacle 0's d_min and a UAV's d_umin: barrier
    b.self.position = obstacles[0].position + Vec3<S>(S(4), 0, 0);
    tally(c.step(b));
    b.self.position = sensed[0].position + Vec3<S>(S(1), 0, 0);
    tally(c.step(b));
    iapf::ControlInput<S> bad = in;  // non-finite own state: zero command
    bad.self.velocity.x() = nan;
    tally(c.step(bad));
    tally(extrapolating.step(in));
    iapf::ControlInput<S> clock = in;  // a non-finite clock: every message rejected
    clock.time = -inf;
    tally(c.step(clock));
    clock.time = nan;
    tally(c.step(clock));
    iapf::ControlInput<S> none;  // nothing sensed, nothing received
    none.self = in.self;
    tally(c.step(none));
  });
  return n;
}

}  // namespace

template <class S>
bool run(const char* scalar) {
  bool ok = true;
  for (auto a : {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27,
                 Algorithm::iapf_consensus, Algorithm::robust, Algorithm::ref27_static_repulsion})
    for (auto rule : {SurfacePointRule::closest_point, SurfacePointRule::centre_line}) {
      const char* rule_name = rule == SurfacePointRule::closest_point ? "closest" : "centre";
      const Counts f = fly_diamond<S>(a, rule, 1200);  // 60 s: past the first obstacles
      const Counts e = edge_cases<S>(a, rule);
      const bool consensus = iapf::is_ref27(a) || a == Algorithm::iapf_consensus ||
                             a == Algorithm::robust;
      // A1 (classic APF) has neither an inter-UAV field nor a +infinity region.
      const bool classic = a == Algorithm::classic_apf;
      // robust's separation level acts only within 30 m, which the diamond (40 m) never is:
      // its edge cases exercise it.
      const bool diamond_pairs = f.inter_uav > 0 || a == Algorithm::robust;
      const bool fields = f.repulsive > 0 && e.repulsive > 0 &&
                          (classic || (diamond_pairs && e.inter_uav > 0 && e.barrier > 0)) &&
                          (!consensus || (f.consensus > 0 && e.consensus > 0));
      std::printf("%-6s %s %-7s: %ld allocations in %ld diamond steps (%ld with obstacle "
                  "force), %ld in %ld edge-case steps\n",
                  scalar, iapf::to_string(a), rule_name, f.allocations, f.steps, f.repulsive,
                  e.allocations, e.steps);
      if (!fields)
        std::printf("  the run does not exercise every term: repulsive %ld/%ld, inter-UAV %ld/%ld, "
                    "consensus %ld/%ld, barrier %ld\n",
                    f.repulsive, e.repulsive, f.inter_uav, e.inter_uav, f.consensus, e.consensus,
                    e.barrier);
      ok &= fields && f.allocations == 0 && e.allocations == 0;
    }
  return ok;
}

int main() {
  bool ok = run<float>("float");
  ok &= run<double>("double");
  ok &= iapf_test::counter_is_live();
  std::printf(ok ? "no allocation in any control step\n" : "FAILED\n");
  return ok ? 0 : 1;
}
