// One iapf::Controller<float> on a Cortex-M7, bare metal (qemu's mps2-an500 board): UAV 1 of the
// paper's diamond, set up as examples/embedding.cpp does (same parameters, length_unit 10 and
// velocity_damping 1), 20 control steps of 50 ms with integrate() (iapf/dynamics.hpp). Prints,
// through semihosting, the first step's acceleration and the final state, which
// scripts/test-cortex-m7.sh compares with the same program built for the host; how many heap
// calls the set-up and the steps made (the steps: none allowed), and the stack the steps used.
// One more step, in clutter (12 obstacles and both neighbours in range), covers the repulsive
// path, which the flight itself (its one obstacle stays beyond d_max) never reaches.
//
// Built with -fno-exceptions -fno-rtti: an invalid configuration shows in Controller::ok().
// IAPF_FW_SCALAR (float unless defined) lets the host build the same program in double too.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iapf/iapf.hpp>

#include "firmware.hpp"

#ifndef IAPF_FW_SCALAR
#define IAPF_FW_SCALAR float
#endif

using S = IAPF_FW_SCALAR;

constexpr int kSteps = 20;

/// The measured unit: one control step. Never inlined, so that its stack frame and its code
/// size stand alone (-fstack-usage, nm), whatever -Os inlines into it.
__attribute__((noinline)) iapf::ControlOutput<S> control_step(const iapf::Controller<S>& c,
                                                              const iapf::ControlInput<S>& in) {
  return c.step(in);
}

int main() {
  // Configuration: validated once, here, as in examples/embedding.cpp (allocates: allowed).
  iapf::ControllerParams<S> params;  // §5.1 gains: gamma = (0.001, 0.5, 1), q = 0.5
  params.repulsive.d_min = S(2.0);   // m
  params.repulsive.d_max = S(20.0);  // m
  params.inter_uav.d_min = S(5.0);   // m
  params.inter_uav.inner_region = iapf::InnerRegion::barrier;
  params.scales.length_unit = S(10.0);  // m (see docs/model.md, deviation 10)
  params.velocity_damping = S(1.0);     // 1/s (deviation 9)

  iapf::UavSetup<S> me;  // UAV 1 of the paper's diamond
  me.id = 1;
  me.target = {S(470.0), S(30.0), S(129.6)};
  me.formation_offset = {S(0.0), S(0.0), S(34.641016)};
  me.links = {{2, S(2.0), S(40.0)}, {3, S(2.0), S(40.0)}};  // a_12 = a_13 = 2, d_uij = 40 m
  const iapf::Controller<S> controller(params, me);
  if (!controller.ok()) {  // no exceptions: the configuration's problems are listed here
    for (const auto& issue : controller.issues())
      std::printf("config error: %s: %s\n", issue.path.c_str(), issue.message.c_str());
    return 2;
  }

  // Buffers owned by the caller, filled by the radio and the perception stack each cycle.
  std::array<iapf::NeighbourMessage<S>, 2> inbox{};
  inbox[0].sender = 2;
  inbox[0].state.position = {S(5.9), S(465.9), S(95.0)};
  inbox[0].formation_offset = {S(-14.142136), S(-14.142136), S(0.0)};
  inbox[1].sender = 3;
  inbox[1].state.position = {S(34.1), S(494.1), S(95.0)};
  inbox[1].formation_offset = {S(14.142136), S(14.142136), S(0.0)};
  std::array<iapf::SensedUav<S>, 2> sensed{
      {{2, inbox[0].state.position}, {3, inbox[1].state.position}}};
  std::array<iapf::Obstacle<S>, 1> obstacles{};
  obstacles[0].shape = iapf::ObstacleShape::sphere;
  obstacles[0].position = {S(135.0), S(365.0), S(95.0)};
  obstacles[0].radius = S(20.0);

  iapf::AgentState<S> state;
  state.position = {S(20.0), S(480.0), S(129.6)};
  state.velocity = {S(3.5), S(-3.5), S(0.0)};
  const iapf::DynamicsParams<S> dynamics{S(10.0)};  // v_max, m/s
  const S dt = S(0.05);                             // 20 Hz

  iapf::ControlOutput<S> first;
  unsigned barrier = 0, used = 0;
  const long heap_setup = fw_heap_bytes();  // before printf's buffers
  const void* const sp = fw_stack_pointer();  // main's: the steps' stack is what lies below
  fw_stack_paint();
  fw_set_phase(1);  // from here on, a heap call is a failure
  for (int k = 0; k < kSteps; ++k) {
    iapf::ControlInput<S> in;
    in.time = S(k) * dt;
    in.self = state;
    in.messages = inbox;
    in.sensed_uavs = sensed;
    in.obstacles = obstacles;
    for (auto& m : inbox) m.stamp = in.time;
    fw_mark_begin();
    const iapf::ControlOutput<S> out = control_step(controller, in);
    fw_mark_end();
    if (k == 0) first = out;
    barrier += out.barrier ? 1u : 0u;
    used += out.messages_used;
    state = iapf::integrate(state, out.acceleration, dt, dynamics);
  }

  // One busy step, apart from the flight (whose obstacle stays out of range): 12 obstacles of
  // the three shapes within d_max, every other one moving, and both neighbours within the
  // inter-UAV field. It runs the repulsive path (planning angle, batches) for the comparison
  // with the host, the stack high-water mark and the instruction count.
  std::array<iapf::Obstacle<S>, 12> clutter{};
  const iapf::Vec3<S> here(S(100), S(400), S(100));
  for (std::size_t i = 0; i < clutter.size(); ++i) {
    const S a = S(0.5236) * S(i);  // 30 degrees apart
    clutter[i].shape = static_cast<iapf::ObstacleShape>(i % 3);
    clutter[i].radius = S(3);
    clutter[i].height = S(120);
    clutter[i].position = here + iapf::Vec3<S>(S(12) * std::cos(a), S(12) * std::sin(a),
                                               i % 3 == 0   ? S(2)      // sphere
                                               : i % 3 == 1 ? S(-100)  // cylinder, 120 m tall
                                                            : S(-5));  // hemisphere
    clutter[i].velocity = i % 2 ? iapf::Vec3<S>(S(1), S(-2), S(0)) : iapf::Vec3<S>::Zero();
  }
  std::array<iapf::NeighbourMessage<S>, 2> near_inbox = inbox;
  near_inbox[0].state.position = here + iapf::Vec3<S>(S(-20), S(-20), S(-30));
  near_inbox[1].state.position = here + iapf::Vec3<S>(S(20), S(20), S(-30));
  std::array<iapf::SensedUav<S>, 2> near_sensed{
      {{2, near_inbox[0].state.position}, {3, near_inbox[1].state.position}}};
  iapf::ControlInput<S> busy_in;
  busy_in.time = S(kSteps) * dt;
  busy_in.self.position = here;
  busy_in.self.velocity = {S(3.5), S(-3.5), S(0.0)};
  for (auto& m : near_inbox) m.stamp = busy_in.time;
  busy_in.messages = near_inbox;
  busy_in.sensed_uavs = near_sensed;
  busy_in.obstacles = clutter;
  fw_mark_begin();
  const iapf::ControlOutput<S> busy = control_step(controller, busy_in);
  fw_mark_end();

  fw_set_phase(2);
  const std::size_t stack = fw_stack_used(sp);

  std::printf("iapf cortex-m7 firmware: %s, Controller<%s>, %d steps of %g s\n",
              fw_bare_metal() ? "bare metal" : "host", sizeof(S) == 4 ? "float" : "double",
              kSteps, double(dt));
  std::printf("acceleration[0] %.9g %.9g %.9g\n", double(first.acceleration.x()),
              double(first.acceleration.y()), double(first.acceleration.z()));
  std::printf("position[%d] %.9g %.9g %.9g\n", kSteps, double(state.position.x()),
              double(state.position.y()), double(state.position.z()));
  std::printf("velocity[%d] %.9g %.9g %.9g\n", kSteps, double(state.velocity.x()),
              double(state.velocity.y()), double(state.velocity.z()));
  std::printf("messages used %u, barrier steps %u\n", used, barrier);
  std::printf("busy acceleration %.9g %.9g %.9g\n", double(busy.acceleration.x()),
              double(busy.acceleration.y()), double(busy.acceleration.z()));
  std::printf("busy repulsive %.9g %.9g %.9g\n", double(busy.repulsive.x()),
              double(busy.repulsive.y()), double(busy.repulsive.z()));
  std::printf("heap calls: set-up %ld (sbrk %ld, heap %ld bytes), steps %ld (sbrk %ld)\n",
              fw_allocations(0), fw_sbrk_calls(0), heap_setup, fw_allocations(1),
              fw_sbrk_calls(1));
  std::printf("stack used below main's stack pointer by the steps: %u bytes\n",
              static_cast<unsigned>(stack));
  const bool ok = fw_allocations(1) == 0 && fw_sbrk_calls(1) == 0 && state.position.allFinite() &&
                  used == 2u * kSteps && !busy.repulsive.isZero() && !busy.barrier &&
                  busy.acceleration.allFinite();
  std::printf("result: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
