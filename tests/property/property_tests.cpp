// Seeded randomized property tests of the control step (STYLE habit 7), float and double, all four
// algorithms. Every case draws a valid configuration (parameters anywhere in their validated
// ranges) and then throws random and degenerate inputs at Controller::step():
//   coincident UAVs, the UAV at its target, at an obstacle centre, inside an obstacle, distances
//   from 1e-12 m to 1e30 m, zero and huge velocities, random obstacle shapes, sizes and velocities
//   (also invalid ones, which the step must ignore), messages that are stale, from the future,
//   NaN, from unknown senders or from the UAV itself, sensed UAVs with NaN positions.
// Invariants, for every input:
//   - step() is noexcept (static_assert) and never throws;
//   - the output acceleration is finite and |u| <= max_acceleration (1 + 8 eps);
//   - a non-finite own state gives exactly zero and invalid_state;
//   - every message is counted as used or ignored;
//   - step() is pure: the same input gives bit-identical output;
//   - with one obstacle and nothing else, a barrier output (inside d_omin) has magnitude
//     max_acceleration and points away from the obstacle (u . n > 0).
//
// Environment: IAPF_PROPERTY_SEED (default 20260101), IAPF_PROPERTY_COUNT (random configurations
// per algorithm and scalar type, default 2000). Each configuration gets 8 random inputs, each
// stepped twice (the determinism check): by default 4 TEST_CASEs x 2 algorithms x 2000 x 8 =
// 128000 random inputs, 256000 step() calls, about a second in Release. A long run, 1e7 random
// inputs (2e7 step() calls, a minute or two):
//   IAPF_PROPERTY_COUNT=156250 ./iapf_property_tests
// A failure prints the seed, the configuration index and the input that broke the invariant;
// rerun with that seed to reproduce.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/fcl/distance.hpp"

namespace {

using iapf::Algorithm;
using iapf::Vec3;

std::uint64_t env_u64(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::strtoull(v, nullptr, 10);
}

std::uint64_t seed() { return env_u64("IAPF_PROPERTY_SEED", 20260101); }
std::uint64_t count() { return env_u64("IAPF_PROPERTY_COUNT", 2000); }

template <class S>
class Gen {
 public:
  explicit Gen(std::uint64_t s) : rng_(s) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  /// log-uniform in [lo, hi], lo > 0
  S log_uniform(double lo, double hi) {
    return static_cast<S>(std::exp(uniform(std::log(lo), std::log(hi))));
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0, 1) < p; }

  Vec3<S> direction() {
    std::normal_distribution<double> n(0, 1);
    for (;;) {
      const Vec3<double> v(n(rng_), n(rng_), n(rng_));
      if (v.norm() > 1e-3) return (v / v.norm()).template cast<S>();
    }
  }
  /// A vector of random direction and a length drawn from one of several scales.
  Vec3<S> vec(double max_log10 = 30) {
    switch (integer(0, 5)) {
      case 0:
        return Vec3<S>::Zero();
      case 1:
        return direction() * log_uniform(1e-12, 1e-6);  // tiny
      case 2:
        return direction() * log_uniform(1e6, std::pow(10.0, max_log10));  // huge
      case 3:
        return Vec3<S>(S(integer(-3, 3)), S(integer(-3, 3)), S(integer(-3, 3)));  // axes
      default:
        return direction() * static_cast<S>(uniform(0, 200));  // ordinary
    }
  }
  S nasty() {
    switch (integer(0, 3)) {
      case 0:
        return std::numeric_limits<S>::quiet_NaN();
      case 1:
        return std::numeric_limits<S>::infinity();
      case 2:
        return -std::numeric_limits<S>::infinity();
      default:
        return std::numeric_limits<S>::max();
    }
  }
  /// Sometimes poisons one coordinate of v.
  Vec3<S> maybe_poison(Vec3<S> v, double p) {
    if (chance(p)) v[integer(0, 2)] = nasty();
    return v;
  }

 private:
  std::mt19937_64 rng_;
};

template <class S>
struct Case {
  iapf::ControllerParams<S> params;
  iapf::DistanceBackend backend = iapf::DistanceBackend::closed_form;
  iapf::UavSetup<S> setup;
  std::vector<iapf::Obstacle<S>> obstacles;
  std::vector<iapf::NeighbourMessage<S>> messages;
  std::vector<iapf::SensedUav<S>> sensed;
};

/// Parameters anywhere in their validated ranges (Controller::validate).
template <class S>
iapf::ControllerParams<S> random_params(Gen<S>& g, Algorithm alg,
                                       iapf::DistanceBackend* backend = nullptr) {
  iapf::ControllerParams<S> p;
  p.algorithm = alg;
  p.gains.gamma1 = g.log_uniform(1e-3, 1e2);
  p.gains.gamma2 = g.log_uniform(1e-3, 1e2);
  p.gains.gamma3 = g.log_uniform(1e-3, 1e2);
  p.attractive.switch_distance = g.log_uniform(1e-2, 1e4);
  p.repulsive.d_min = g.log_uniform(1e-3, 1e2);
  p.repulsive.d_max = p.repulsive.d_min * (S(1) + g.log_uniform(1e-2, 1e2));
  p.repulsive.q = static_cast<S>(g.uniform(0.01, 0.99));
  p.repulsive.use_obstacle_speed = g.chance(0.8);
  p.inter_uav.d_min = g.log_uniform(1e-3, 1e2);
  p.inter_uav.d_max = p.inter_uav.d_min * (S(1) + g.log_uniform(1e-2, 1e2));
  p.inter_uav.attraction =
      g.chance(0.5) ? iapf::InterUavAttraction::literal : iapf::InterUavAttraction::deviation;
  p.inter_uav.inner_region = g.chance(0.5) ? iapf::InnerRegion::zero : iapf::InnerRegion::barrier;
  p.classic.attractive_gain = g.log_uniform(1e-3, 1e2);
  p.classic.repulsive_gain = g.log_uniform(1e-3, 1e3);
  p.classic.influence_distance = g.log_uniform(1e-2, 1e3);
  p.scales.length_unit = g.chance(0.5) ? S(1) : g.log_uniform(1e-3, 1e3);
  p.scales.velocity_unit = g.chance(0.5) ? S(1) : g.log_uniform(1e-3, 1e3);
  p.scales.exponent_cap = static_cast<S>(g.uniform(1e-3, 60));
  p.scales.force_limit = g.log_uniform(1e-3, 1e9);  // validate()'s window (validation.hpp)
  p.surface_point =
      g.chance(0.7) ? iapf::SurfacePointRule::closest_point : iapf::SurfacePointRule::centre_line;
  const iapf::DistanceBackend b =
      g.chance(0.8) ? iapf::DistanceBackend::closed_form : iapf::DistanceBackend::fcl;
  if (backend) *backend = b;
  p.unlinked_weight = g.chance(0.3) ? S(0) : g.log_uniform(1e-3, 1e2);
  p.unlinked_distance = g.log_uniform(1e-2, 1e3);
  p.velocity_damping = g.chance(0.5) ? S(0) : g.log_uniform(1e-3, 1e2);
  p.max_acceleration = g.log_uniform(1e-3, 1e9);
  p.message_timeout = g.chance(0.5) ? std::numeric_limits<S>::infinity() : g.log_uniform(1e-3, 1e3);
  return p;
}

template <class S>
Case<S> random_case(Gen<S>& g, Algorithm alg) {
  Case<S> c;
  c.params = random_params(g, alg, &c.backend);
  iapf::UavSetup<S>& u = c.setup;
  u.id = g.integer(1, 8);
  u.target = g.vec(7);  // validate() keeps configured coordinates within +-1e7 (inputs: any)
  u.formation_offset = g.vec(6);
  u.expected_velocity = g.vec(3);
  const int links = g.integer(0, 5);
  for (int j = 1; j <= 8 && static_cast<int>(u.links.size()) < links; ++j) {
    if (j == u.id || g.chance(0.3)) continue;
    u.links.push_back({j, g.log_uniform(1e-3, 1e2), g.log_uniform(1e-3, 1e4)});
  }
  return c;
}

/// A fresh random input around the case's configuration: degenerate placements on purpose.
template <class S>
iapf::ControlInput<S> random_input(Gen<S>& g, Case<S>& c) {
  c.obstacles.clear();
  c.messages.clear();
  c.sensed.clear();
  const int m = g.integer(0, 5);
  for (int k = 0; k < m; ++k) {
    iapf::Obstacle<S> o;
    o.shape = static_cast<iapf::ObstacleShape>(g.integer(0, 2));
    o.position = g.vec(g.chance(0.5) ? 3 : 30);
    o.radius = g.chance(0.1) ? g.log_uniform(1e-12, 1e-3) : g.log_uniform(1e-3, 1e3);
    o.height = g.log_uniform(1e-6, 1e3);
    o.velocity = g.chance(0.5) ? Vec3<S>::Zero() : g.vec(4);
    if (g.chance(0.05)) o.radius = g.chance(0.5) ? -o.radius : g.nasty();  // invalid: ignored
    o.position = g.maybe_poison(o.position, 0.03);
    o.velocity = g.maybe_poison(o.velocity, 0.03);
    c.obstacles.push_back(o);
  }

  iapf::ControlInput<S> in;
  in.time = g.chance(0.02) ? g.nasty() : static_cast<S>(g.uniform(0, 1000));
  // Where the UAV is: ordinary, at its target, at / inside an obstacle, near another UAV.
  Vec3<S> x = g.vec();
  switch (g.integer(0, 6)) {
    case 0:
      x = c.setup.target;
      break;
    case 1:
      x = c.setup.target + g.direction() * g.log_uniform(1e-12, 1e-3);
      break;
    case 2:
      if (!c.obstacles.empty()) x = c.obstacles[0].geometric_centre();
      break;
    case 3:
      if (!c.obstacles.empty())  // inside or just around the surface
        x = c.obstacles[0].position +
            g.direction() * (c.obstacles[0].radius * S(g.uniform(0, 1.2)));
      break;
    default:
      break;
  }
  in.self.position = g.maybe_poison(x, 0.02);
  in.self.velocity = g.maybe_poison(g.chance(0.3) ? Vec3<S>::Zero() : g.vec(8), 0.02);

  const int n_sensed = g.integer(0, 5);
  for (int k = 0; k < n_sensed; ++k) {
    iapf::SensedUav<S> s;
    s.id = g.chance(0.2) ? -1 : g.integer(0, 9);  // unknown, self, linked or not
    switch (g.integer(0, 3)) {
      case 0:
        s.position = in.self.position;
        break;  // coincident
      case 1:
        s.position = in.self.position + g.direction() * g.log_uniform(1e-12, 1e-6);
        break;
      default:
        s.position = in.self.position + g.vec();
        break;
    }
    s.position = g.maybe_poison(s.position, 0.03);
    c.sensed.push_back(s);
  }
  const int n_msg = g.integer(0, 5);
  for (int k = 0; k < n_msg; ++k) {
    iapf::NeighbourMessage<S> msg;
    msg.sender = g.integer(-1, 9);
    msg.stamp = in.time - static_cast<S>(g.uniform(-10, 2000));  // fresh, stale, from the future
    if (g.chance(0.03)) msg.stamp = g.nasty();
    msg.state.position = g.maybe_poison(g.chance(0.2) ? in.self.position : g.vec(), 0.03);
    msg.state.velocity = g.maybe_poison(g.vec(8), 0.03);
    msg.formation_offset = g.maybe_poison(g.vec(6), 0.03);
    msg.expected_velocity = g.maybe_poison(g.vec(3), 0.03);
    c.messages.push_back(msg);
  }
  in.obstacles = iapf::Span<const iapf::Obstacle<S>>(c.obstacles.data(), c.obstacles.size());
  in.messages = iapf::Span<const iapf::NeighbourMessage<S>>(c.messages.data(), c.messages.size());
  in.sensed_uavs = iapf::Span<const iapf::SensedUav<S>>(c.sensed.data(), c.sensed.size());
  return in;
}

template <class S>
std::string show(const Vec3<S>& v) {
  std::ostringstream os;
  os.precision(std::numeric_limits<S>::max_digits10);
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

template <class S>
std::string describe(const Case<S>& c, const iapf::ControlInput<S>& in) {
  std::ostringstream os;
  os.precision(std::numeric_limits<S>::max_digits10);
  os << "self x=" << show(in.self.position) << " v=" << show(in.self.velocity)
     << " target=" << show(c.setup.target) << " t=" << in.time
     << " max_acc=" << c.params.max_acceleration << " d_min=" << c.params.repulsive.d_min
     << " d_max=" << c.params.repulsive.d_max << " L=" << c.params.scales.length_unit
     << " obstacles=" << c.obstacles.size() << " messages=" << c.messages.size()
     << " sensed=" << c.sensed.size();
  for (const auto& o : c.obstacles)
    os << "\n  obstacle shape=" << static_cast<int>(o.shape) << " p=" << show(o.position)
       << " r=" << o.radius << " h=" << o.height << " v=" << show(o.velocity);
  return os.str();
}

template <class S>
double norm_d(const Vec3<S>& v) {
  return v.template cast<double>().norm();
}

template <class S>
bool bit_equal(const Vec3<S>& a, const Vec3<S>& b) {
  for (int k = 0; k < 3; ++k)
    if (!(a[k] == b[k]) && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
  return true;
}

constexpr int kInputsPerCase = 8;

/// Runs count() random configurations of `alg`, each with kInputsPerCase random inputs.
template <class S>
void check_step_invariants(Algorithm alg) {
  static_assert(noexcept(std::declval<const iapf::Controller<S>&>().step(
                    std::declval<const iapf::ControlInput<S>&>())),
                "Controller::step must be noexcept");
  const std::uint64_t s = seed() ^ (static_cast<std::uint64_t>(alg) * 0x9E3779B97F4A7C15ull) ^
                          (sizeof(S) == 4 ? 0x5151ull : 0);
  Gen<S> g(s);
  const std::uint64_t n = count();
  const S eps = std::numeric_limits<S>::epsilon();
  std::uint64_t steps = 0, failures = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    Case<S> c = random_case(g, alg);
    // valid by construction: never throws
    const iapf::Controller<S, iapf::SelectableDistance> ctl(c.params, c.setup,
                                                            iapf::SelectableDistance{c.backend});
    REQUIRE(ctl.ok());
    for (int r = 0; r < kInputsPerCase; ++r) {
      const iapf::ControlInput<S> in = random_input(g, c);
      const iapf::ControlOutput<S> out = ctl.step(in);
      ++steps;
      const Vec3<S>& u = out.acceleration;
      std::string broken;
      if (!u.allFinite()) broken += " acceleration not finite;";
      // Norms in double: a float |u| near 1e30 squares past FLT_MAX.
      if (!(norm_d(u) <= double(iapf::effective_max_acceleration(c.params)) *
                             (1.0 + 8.0 * double(eps))))
        broken += " |u| above max_acceleration;";
      const bool self_ok = in.self.position.allFinite() && in.self.velocity.allFinite();
      if (!self_ok && !(out.invalid_state && u.isZero())) broken += " bad own state not zeroed;";
      if (self_ok && out.messages_used + out.messages_ignored != in.messages.size())
        broken += " messages miscounted;";
      const iapf::ControlOutput<S> again = ctl.step(in);
      if (!bit_equal(again.acceleration, u) || again.barrier != out.barrier)
        broken += " step() not deterministic;";
      if (!broken.empty()) {
        ++failures;
        if (failures <= 5) {
          INFO("seed " << seed() << " (stream " << s << "), configuration " << k << ", input " << r
                       << ", algorithm " << iapf::to_string(alg) << ", scalar "
                       << (sizeof(S) == 4 ? "float" : "double") << ":" << broken << "\n  u = "
                       << show(u) << " |u| = " << norm_d(u) << "\n  " << describe(c, in));
          CHECK(broken.empty());
        }
      }
    }
  }
  INFO(steps << " step() calls, " << failures << " broke an invariant");
  CHECK(failures == 0);
  CHECK(steps == n * kInputsPerCase);
}

/// One valid obstacle, nothing else, the UAV placed inside the d_omin shell (or the obstacle):
/// the barrier decides alone and pushes outward with exactly max_acceleration.
template <class S>
void check_barrier_direction(Algorithm alg) {
  Gen<S> g(seed() ^ 0xBA221E2ull ^ static_cast<std::uint64_t>(alg) ^ (sizeof(S) == 4 ? 7u : 0u));
  const std::uint64_t n = count() * 4;
  std::uint64_t barriers = 0, failures = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    iapf::ControllerParams<S> p = random_params(g, alg);
    p.surface_point = iapf::SurfacePointRule::closest_point;
    p.scales.length_unit = S(1);
    iapf::UavSetup<S> u;
    u.id = 1;
    u.target = Vec3<S>(S(g.uniform(-500, 500)), S(g.uniform(-500, 500)), S(g.uniform(0, 200)));
    const iapf::Controller<S> ctl(p, u);
    iapf::Obstacle<S> o;
    o.shape = static_cast<iapf::ObstacleShape>(g.integer(0, 2));
    o.position = Vec3<S>(S(g.uniform(-100, 100)), S(g.uniform(-100, 100)), S(g.uniform(0, 50)));
    o.radius = static_cast<S>(g.uniform(0.5, 30));
    o.height = static_cast<S>(g.uniform(0.5, 60));
    o.velocity = g.chance(0.5) ? Vec3<S>::Zero() : Vec3<S>(g.direction() * S(g.uniform(0, 10)));
    // Classic APF's barrier is at the surface itself (d <= tiny); the others' at d_omin.
    const S shell = alg == Algorithm::classic_apf ? S(0) : p.repulsive.d_min;
    const Vec3<S> x = o.geometric_centre() + g.direction() * S(g.uniform(0, o.radius + shell + 1));
    const iapf::SurfacePoint<S> sp = iapf::closest_surface_point(o, x);
    iapf::ControlInput<S> in;
    in.self.position = x;
    in.self.velocity = g.direction() * S(g.uniform(0, 10));
    in.obstacles = iapf::Span<const iapf::Obstacle<S>>(&o, 1);
    const iapf::ControlOutput<S> out = ctl.step(in);
    if (!out.barrier) continue;
    ++barriers;
    const double mag = norm_d(out.acceleration);
    const double along =
        out.acceleration.template cast<double>().dot(sp.normal.template cast<double>());
    const double max_acc = p.max_acceleration;
    const bool ok = std::abs(mag - max_acc) <= 1e-3 * max_acc && along > 0.99 * mag;
    if (!ok && ++failures <= 5) {
      INFO("seed " << seed() << " configuration " << k << " " << iapf::to_string(alg)
                   << ": barrier output " << show(out.acceleration) << " |u| = " << mag
                   << " max_acc " << p.max_acceleration << " normal " << show(sp.normal)
                   << " signed distance " << sp.signed_distance << " x = " << show(x));
      CHECK(ok);
    }
  }
  INFO(barriers << " barrier outputs of " << n << " configurations");
  CHECK(failures == 0);
  CHECK(barriers > n / 10);  // the placement really exercises the barrier
}

/// An invalid configuration: with exceptions the constructor throws std::invalid_argument
/// naming every problem (compiled without exceptions: tests/noexcept/).
template <class S>
void check_invalid_config_throws() {
  iapf::ControllerParams<S> p;
  p.repulsive.q = S(1.5);
  p.gains.gamma1 = S(0);
  iapf::UavSetup<S> u;
  u.id = 1;
  u.links.push_back({1, S(1), S(1)});  // links to itself
  try {
    const iapf::Controller<S> ctl(p, u);
    FAIL("the constructor accepted an invalid configuration");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("controller.repulsive.q") != std::string::npos);
    CHECK(what.find("controller.gains.gamma1") != std::string::npos);
    CHECK(what.find("uav.links[0].neighbour") != std::string::npos);
  }
}

}  // namespace

TEST_CASE("step invariants, float, A1 A2", "[property]") {
  check_step_invariants<float>(Algorithm::classic_apf);
  check_step_invariants<float>(Algorithm::iapf);
}
TEST_CASE("step invariants, float, A3 A4", "[property]") {
  check_step_invariants<float>(Algorithm::ref27);
  check_step_invariants<float>(Algorithm::iapf_consensus);
}
TEST_CASE("step invariants, double, A1 A2", "[property]") {
  check_step_invariants<double>(Algorithm::classic_apf);
  check_step_invariants<double>(Algorithm::iapf);
}
TEST_CASE("step invariants, double, A3 A4", "[property]") {
  check_step_invariants<double>(Algorithm::ref27);
  check_step_invariants<double>(Algorithm::iapf_consensus);
}
TEST_CASE("step invariants, float and double, robust (ours)", "[property]") {
  check_step_invariants<float>(Algorithm::robust);
  check_step_invariants<double>(Algorithm::robust);
}
TEST_CASE("step invariants, float and double, a3_static_repulsion (ours)", "[property]") {
  check_step_invariants<float>(Algorithm::ref27_static_repulsion);
  check_step_invariants<double>(Algorithm::ref27_static_repulsion);
}
TEST_CASE("barrier pushes outward with max_acceleration, float", "[property]") {
  for (Algorithm a :
       {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27, Algorithm::iapf_consensus,
        Algorithm::ref27_static_repulsion})
    check_barrier_direction<float>(a);
}
TEST_CASE("barrier pushes outward with max_acceleration, double", "[property]") {
  for (Algorithm a :
       {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27, Algorithm::iapf_consensus,
        Algorithm::ref27_static_repulsion})
    check_barrier_direction<double>(a);
}
TEST_CASE("invalid configuration throws naming every field", "[property]") {
  check_invalid_config_throws<float>();
  check_invalid_config_throws<double>();
}
