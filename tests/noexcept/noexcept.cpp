// iapf::core compiles and works without exceptions and without RTTI (-fno-exceptions -fno-rtti):
// a flight computer build disables both. Includes the core's umbrella, iapf/iapf.hpp (types,
// validation, fields/*, consensus, obstacles, dynamics, controller), linked against iapf::core
// alone (Eigen). Runs control steps of every
// algorithm in float and double, and shows that an invalid configuration is reported through
// Controller::ok() / issues() (the constructor throws only when exceptions are enabled) and that
// step() of such a controller returns a zero command. Exit status 0 = every check passed.
//
// Not in the set: iapf/sim/ (simulation and evaluation, off board) and iapf/fcl/.
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "tests/noexcept/noexcept.cpp must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "tests/noexcept/noexcept.cpp must be compiled with -fno-rtti"
#endif

#include <cmath>
#include <cstdio>
#include <string>

#include "iapf/iapf.hpp"

namespace {

int g_failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    ++g_failures;
    std::printf("FAIL: %s\n", what);
  }
}

template <class S>
void run_valid(iapf::Algorithm alg) {
  using iapf::Vec3;
  iapf::ControllerParams<S> p;
  p.algorithm = alg;
  p.max_acceleration = S(5);
  iapf::UavSetup<S> u;
  u.id = 1;
  u.target = Vec3<S>(100, 0, 10);
  u.formation_offset = Vec3<S>(0, -5, 0);
  u.links.push_back({2, S(1), S(10)});
  const iapf::Controller<S> ctl(p, u);
  check(ctl.ok(), "a valid configuration is ok()");
  check(ctl.issues().empty(), "a valid configuration has no issues");

  iapf::Obstacle<S> obstacles[2];
  obstacles[0].shape = iapf::ObstacleShape::cylinder;
  obstacles[0].position = Vec3<S>(20, 1, 0);
  obstacles[0].radius = S(3);
  obstacles[0].height = S(30);
  obstacles[1].shape = iapf::ObstacleShape::sphere;
  obstacles[1].position = Vec3<S>(40, -2, 10);
  obstacles[1].radius = S(4);
  obstacles[1].velocity = Vec3<S>(0, 1, 0);
  iapf::NeighbourMessage<S> msg;
  msg.sender = 2;
  msg.state.position = Vec3<S>(0, 10, 10);
  msg.formation_offset = Vec3<S>(0, 5, 0);
  iapf::SensedUav<S> sensed;
  sensed.id = 2;
  sensed.position = msg.state.position;

  iapf::AgentState<S> s;
  s.position = Vec3<S>(0, 0, 10);
  iapf::DynamicsParams<S> dyn;
  bool barrier_free = true;
  for (int k = 0; k < 400; ++k) {
    iapf::ControlInput<S> in;
    in.time = S(k) * S(0.05);
    in.self = s;
    in.obstacles = iapf::Span<const iapf::Obstacle<S>>(obstacles, 2);
    in.messages = iapf::Span<const iapf::NeighbourMessage<S>>(&msg, 1);
    in.sensed_uavs = iapf::Span<const iapf::SensedUav<S>>(&sensed, 1);
    const iapf::ControlOutput<S> out = ctl.step(in);
    if (!out.acceleration.allFinite() || out.acceleration.norm() > p.max_acceleration * S(1.0001))
      barrier_free = false;
    s = iapf::integrate(s, out.acceleration, S(0.05), dyn);
  }
  check(barrier_free, "every output finite and within max_acceleration");
  check(s.position.allFinite() && s.velocity.allFinite(), "the integrated state stays finite");
  check(s.position.x() > S(1), "the UAV moved towards its target");
}

template <class S>
void run_invalid() {
  iapf::ControllerParams<S> p;
  p.repulsive.q = S(1.5);  // outside (0, 1)
  p.gains.gamma2 = S(-1);
  iapf::UavSetup<S> u;
  u.id = 1;
  u.links.push_back({1, S(1), S(1)});   // a link to itself
  const iapf::Controller<S> ctl(p, u);  // no exceptions: constructs, reports through ok()
  check(!ctl.ok(), "an invalid configuration is not ok()");
  bool q = false, gamma2 = false, self_link = false;
  for (const iapf::ConfigIssue& i : ctl.issues()) {
    std::printf("  reported: %s: %s\n", i.path.c_str(), i.message.c_str());
    q = q || i.path == "controller.repulsive.q";
    gamma2 = gamma2 || i.path == "controller.gains.gamma2";
    self_link = self_link || i.path == "uav.links[0].neighbour";
  }
  check(q && gamma2 && self_link, "issues() names controller.repulsive.q, gains.gamma2, links[0]");
  iapf::ControlInput<S> in;
  in.self.position = iapf::Vec3<S>(1, 2, 3);
  const iapf::ControlOutput<S> out = ctl.step(in);
  check(out.acceleration.isZero(), "step() of an invalid controller is a zero command");

  // Obstacle validation reports through the same issues list.
  iapf::ObstacleTrack<S> bad;
  bad.body.radius = S(-1);
  check(iapf::validate(bad, "obstacles[0]").size() == 1, "obstacle validation reports");
}

}  // namespace

int main() {
  for (iapf::Algorithm a :
       {iapf::Algorithm::classic_apf, iapf::Algorithm::iapf, iapf::Algorithm::ref27,
        iapf::Algorithm::iapf_consensus, iapf::Algorithm::ref27_static_repulsion}) {
    run_valid<float>(a);
    run_valid<double>(a);
  }
  run_invalid<float>();
  run_invalid<double>();
  if (g_failures) {
    std::printf("%d check(s) failed\n", g_failures);
    return 1;
  }
  std::printf("ok: iapf::core without exceptions and RTTI\n");
  return 0;
}
