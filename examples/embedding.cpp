// Embedding iapf in flight software: one UAV computes its own control input at a fixed rate from
// its own state, what its neighbours sent and what it senses. Built by the install test against
// an installed iapf (find_package(iapf COMPONENTS core) + iapf::core: Eigen only) and shown
// verbatim in README.md (tests/readme_snippet.py checks that they are the same).
#include <array>
#include <cstdio>
#include <iapf/iapf.hpp>

int main() {
  using S = double;
  // Configuration: validated once, here. Throws std::invalid_argument naming every bad field.
  iapf::ControllerParams<S> params;  // §5.1 gains: gamma = (0.001, 0.5, 1), q = 0.5
  params.repulsive.d_min = 2.0;      // m
  params.repulsive.d_max = 20.0;     // m
  params.inter_uav.d_min = 5.0;      // m
  params.inter_uav.inner_region = iapf::InnerRegion::barrier;
  params.scales.length_unit = 10.0;  // m (see docs/model.md, deviation 10)
  params.velocity_damping = 1.0;     // 1/s (deviation 9)

  iapf::UavSetup<S> me;  // UAV 1 of the paper's diamond
  me.id = 1;
  me.target = {470.0, 30.0, 129.6};
  me.formation_offset = {0.0, 0.0, 34.641016};
  me.links = {{2, 2.0, 40.0}, {3, 2.0, 40.0}};  // a_12 = a_13 = 2, d_uij = 40 m
  const iapf::Controller<S> controller(params, me);

  // Buffers owned by the caller, filled by the radio and the perception stack each cycle.
  std::array<iapf::NeighbourMessage<S>, 2> inbox{};
  inbox[0].sender = 2;
  inbox[0].state.position = {5.9, 465.9, 95.0};
  inbox[0].formation_offset = {-14.142136, -14.142136, 0.0};
  inbox[1].sender = 3;
  inbox[1].state.position = {34.1, 494.1, 95.0};
  inbox[1].formation_offset = {14.142136, 14.142136, 0.0};
  std::array<iapf::SensedUav<S>, 2> sensed{
      {{2, inbox[0].state.position}, {3, inbox[1].state.position}}};
  std::array<iapf::Obstacle<S>, 1> obstacles{};
  obstacles[0].shape = iapf::ObstacleShape::sphere;
  obstacles[0].position = {135.0, 365.0, 95.0};
  obstacles[0].radius = 20.0;

  iapf::AgentState<S> state;
  state.position = {20.0, 480.0, 129.6};
  state.velocity = {3.5, -3.5, 0.0};
  const iapf::DynamicsParams<S> dynamics{10.0};  // v_max, m/s
  const S dt = 0.05;                             // 20 Hz

  for (int k = 0; k < 20; ++k) {  // the fixed-rate loop: step() is noexcept and allocates nothing
    iapf::ControlInput<S> in;
    in.time = k * dt;
    in.self = state;
    in.messages = inbox;
    in.sensed_uavs = sensed;
    in.obstacles = obstacles;
    for (auto& m : inbox) m.stamp = in.time;
    const iapf::ControlOutput<S> out = controller.step(in);
    state = iapf::integrate(state, out.acceleration, dt, dynamics);  // or hand u to the autopilot
  }
  std::printf("UAV 1 after 1 s: (%.2f, %.2f, %.2f) m\n", state.position.x(), state.position.y(),
              state.position.z());
  return state.position.allFinite() ? 0 : 1;
}
