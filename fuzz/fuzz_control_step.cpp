// libFuzzer target: bytes -> controller parameters, UAV set-up and one ControlInput -> step().
// Parameters are mapped into their validated ranges (and the configuration is checked with
// Controller::validate, skipped when rejected); the input's numbers are raw bit patterns, so NaN,
// +-inf, subnormals and 1e300 reach step() as they are. Asserts that step() returns a finite
// acceleration with |u| <= max_acceleration (1 + 8 eps), a zero command for a non-finite own
// state, and counts every message. The first byte selects float or double. Built and run by
// scripts/fuzz.sh; seed corpus in fuzz/corpus/control_step/.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/fcl/distance.hpp"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  std::uint8_t byte() { return i_ < n_ ? d_[i_++] : 0; }
  template <class T>
  T raw() {  // a raw bit pattern (zero-padded past the end)
    unsigned char b[sizeof(T)] = {};
    for (std::size_t k = 0; k < sizeof(T); ++k) b[k] = byte();
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  /// log-uniform in [lo, hi] from 16 bits
  double in(double lo, double hi) {
    const unsigned v = byte() | (unsigned(byte()) << 8);
    return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * (v / 65535.0));
  }
  double unit() { return byte() / 255.0; }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

template <class S>
[[noreturn]] void fail(const char* what, const iapf::Vec3<S>& u) {
  std::fprintf(stderr, "control step invariant broken: %s, u = [%g, %g, %g]\n", what, double(u.x()),
               double(u.y()), double(u.z()));
  std::abort();
}

template <class S>
iapf::Vec3<S> vec(Bytes& b) {
  return {b.raw<S>(), b.raw<S>(), b.raw<S>()};
}

template <class S>
void run(Bytes& b) {
  iapf::ControllerParams<S> p;
  p.algorithm = static_cast<iapf::Algorithm>(b.byte() % 4);
  p.gains.gamma1 = S(b.in(1e-3, 1e2));
  p.gains.gamma2 = S(b.in(1e-3, 1e2));
  p.gains.gamma3 = S(b.in(1e-3, 1e2));
  p.attractive.switch_distance = S(b.in(1e-2, 1e4));
  p.repulsive.d_min = S(b.in(1e-3, 1e2));
  p.repulsive.d_max = p.repulsive.d_min * S(1 + b.in(1e-2, 1e2));
  p.repulsive.q = S(0.01 + 0.98 * b.unit());
  p.repulsive.use_obstacle_speed = b.byte() & 1;
  p.inter_uav.d_min = S(b.in(1e-3, 1e2));
  p.inter_uav.d_max = p.inter_uav.d_min * S(1 + b.in(1e-2, 1e2));
  const std::uint8_t modes = b.byte();
  p.inter_uav.attraction =
      modes & 1 ? iapf::InterUavAttraction::literal : iapf::InterUavAttraction::deviation;
  p.inter_uav.inner_region = modes & 2 ? iapf::InnerRegion::zero : iapf::InnerRegion::barrier;
  p.surface_point =
      modes & 4 ? iapf::SurfacePointRule::closest_point : iapf::SurfacePointRule::centre_line;
  const iapf::SelectableDistance distance{modes & 8 ? iapf::DistanceBackend::closed_form
                                                    : iapf::DistanceBackend::fcl};
  p.classic.attractive_gain = S(b.in(1e-3, 1e2));
  p.classic.repulsive_gain = S(b.in(1e-3, 1e3));
  p.classic.influence_distance = S(b.in(1e-2, 1e3));
  p.scales.length_unit = S(b.in(1e-3, 1e3));
  p.scales.velocity_unit = S(b.in(1e-3, 1e3));
  p.scales.exponent_cap = S(60 * b.in(1e-4, 1));
  p.scales.force_limit = S(b.in(1e-3, 1e30));
  p.unlinked_weight = S(b.in(1e-3, 1e2) - 1e-3);
  p.unlinked_distance = S(b.in(1e-2, 1e3));
  p.velocity_damping = S(b.in(1e-3, 1e2) - 1e-3);
  p.max_acceleration = S(b.in(1e-3, 1e30));
  p.message_timeout = modes & 16 ? std::numeric_limits<S>::infinity() : S(b.in(1e-3, 1e3));

  iapf::UavSetup<S> u;
  u.id = 1 + b.byte() % 8;
  u.target = vec<S>(b);
  u.formation_offset = vec<S>(b);
  u.expected_velocity = vec<S>(b);
  const int links = b.byte() % 6;
  for (int k = 0; k < links; ++k)
    u.links.push_back({1 + b.byte() % 8, S(b.in(1e-3, 1e2)), S(b.in(1e-3, 1e4))});
  if (!iapf::Controller<S>::validate(p, u).empty()) return;  // only valid configurations
  const iapf::Controller<S, iapf::SelectableDistance> ctl(p, u, distance);

  std::vector<iapf::Obstacle<S>> obstacles(b.byte() % 5);
  for (auto& o : obstacles) {
    o.shape = static_cast<iapf::ObstacleShape>(b.byte() % 3);
    o.position = vec<S>(b);
    o.radius = b.raw<S>();
    o.height = b.raw<S>();
    o.velocity = vec<S>(b);
  }
  std::vector<iapf::NeighbourMessage<S>> messages(b.byte() % 5);
  for (auto& m : messages) {
    m.sender = static_cast<int>(b.byte() % 11) - 1;
    m.stamp = b.raw<S>();
    m.state.position = vec<S>(b);
    m.state.velocity = vec<S>(b);
    m.formation_offset = vec<S>(b);
    m.expected_velocity = vec<S>(b);
  }
  std::vector<iapf::SensedUav<S>> sensed(b.byte() % 5);
  for (auto& s : sensed) {
    s.id = static_cast<int>(b.byte() % 11) - 1;
    s.position = vec<S>(b);
  }
  iapf::ControlInput<S> in;
  in.time = b.raw<S>();
  in.self.position = vec<S>(b);
  in.self.velocity = vec<S>(b);
  in.obstacles = iapf::Span<const iapf::Obstacle<S>>(obstacles.data(), obstacles.size());
  in.messages = iapf::Span<const iapf::NeighbourMessage<S>>(messages.data(), messages.size());
  in.sensed_uavs = iapf::Span<const iapf::SensedUav<S>>(sensed.data(), sensed.size());

  static_assert(noexcept(ctl.step(in)), "Controller::step must be noexcept");
  const iapf::ControlOutput<S> out = ctl.step(in);
  const iapf::Vec3<S>& a = out.acceleration;
  if (!a.allFinite()) fail("acceleration not finite", a);
  const double limit =
      double(p.max_acceleration) * (1 + 8 * double(std::numeric_limits<S>::epsilon()));
  if (!(a.template cast<double>().norm() <= limit)) fail("|u| above max_acceleration", a);
  const bool self_ok = in.self.position.allFinite() && in.self.velocity.allFinite();
  if (!self_ok && !(out.invalid_state && a.isZero())) fail("non-finite own state not zeroed", a);
  if (self_ok && out.messages_used + out.messages_ignored != messages.size())
    fail("messages miscounted", a);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  if (b.byte() & 1)
    run<float>(b);
  else
    run<double>(b);
  return 0;
}
