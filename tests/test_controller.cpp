// Tests include/iapf/controller.hpp.
// The per-UAV control law (Eq. 27) and the baselines of §5.2, as one UAV computes it on board.
#include <catch2/catch.hpp>
#include <algorithm>
#include <limits>
#include <string>
#include <random>
#include <vector>

#include "iapf/controller.hpp"
#include "support/diamond_uav.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using iapf_test::paper_params;
using iapf_test::uav1;

namespace {

template <class S>
NeighbourMessage<S> message(int sender, const Vec3<S>& x, const Vec3<S>& v, const Vec3<S>& offset,
                            S stamp = S(0)) {
  NeighbourMessage<S> m;
  m.sender = sender;
  m.stamp = stamp;
  m.state.position = x;
  m.state.velocity = v;
  m.formation_offset = offset;
  return m;
}

}  // namespace

TEST_CASE("A4 output is u_c + gamma3 (F_ut + sum F_uop + sum F_uij) (Eq. 27)", "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  p.gains.gamma3 = 0.7;
  const Controller<S> c(p, uav1<S>());
  AgentState<S> self;
  self.position = Vec3<S>(100, 300, 120);
  self.velocity = Vec3<S>(3, -3, 0.5);
  const std::vector<NeighbourMessage<S>> msgs = {
      message<S>(2, Vec3<S>(85, 290, 90), Vec3<S>(3.5, -3.5, 0), Vec3<S>(-14.14, -14.14, 0)),
      message<S>(3, Vec3<S>(118, 312, 88), Vec3<S>(2.5, -3.0, 0), Vec3<S>(14.14, 14.14, 0))};
  const std::vector<SensedUav<S>> sensed = {{2, msgs[0].state.position},
                                            {3, msgs[1].state.position}};
  Obstacle<S> sphere;
  sphere.position = Vec3<S>(110, 300, 100);
  sphere.radius = 10;
  const std::vector<Obstacle<S>> obstacles = {sphere};
  ControlInput<S> in;
  in.self = self;
  in.messages = msgs;
  in.sensed_uavs = sensed;
  in.obstacles = obstacles;
  const ControlOutput<S> out = c.step(in);

  // The same sum assembled from the kernels by hand.
  FieldScales<S> sc;
  Vec3<S> u_c = Vec3<S>::Zero();
  const auto own = formation_error<S>(self, uav1<S>().formation_offset, Vec3<S>::Zero());
  for (const auto& m : msgs)
    u_c += consensus_term(own, formation_error<S>(m.state, m.formation_offset, Vec3<S>::Zero()),
                          2.0, p.gains);
  const Vec3<S> f_att = attractive_force(self.position, uav1<S>().target, p.attractive, sc).force;
  const SurfacePoint<S> sp = closest_surface_point(sphere, self.position);
  ObstacleView<S> view{sp.point, sp.normal, sp.signed_distance, sphere.geometric_centre(), 0.0};
  const Vec3<S> f_rep =
      repulsive_force(self.position, uav1<S>().target, view, p.repulsive, sc).force;
  Vec3<S> f_uav = Vec3<S>::Zero();
  for (const auto& m : msgs)
    f_uav += inter_uav_force(self.position, m.state.position, 2.0, 40.0, p.inter_uav, sc).force;
  const Vec3<S> expected = u_c + 0.7 * (f_att + f_rep + f_uav);
  CHECK(out.messages_used == 2);
  CHECK_FALSE(out.barrier);
  CHECK((out.consensus - u_c).norm() < 1e-12);
  CHECK(f_rep.norm() > 0);  // the obstacle is in range: the test exercises every term
  CHECK((out.acceleration - expected).norm() < 1e-9 * expected.norm());
}

TEST_CASE("the baselines differ from A4 exactly as §5.2 describes", "[controller]") {
  using S = double;
  AgentState<S> self;
  self.position = Vec3<S>(100, 300, 120);
  self.velocity = Vec3<S>(3, -3, 0);
  const std::vector<NeighbourMessage<S>> msgs = {
      message<S>(2, Vec3<S>(70, 300, 120), Vec3<S>(0, 0, 0), Vec3<S>(-14.14, -14.14, 0))};
  const std::vector<SensedUav<S>> sensed = {{2, msgs[0].state.position}};
  Obstacle<S> moving;
  moving.position = Vec3<S>(112, 300, 120);
  moving.radius = 5;
  moving.velocity = Vec3<S>(0, 2, 0);
  const std::vector<Obstacle<S>> obstacles = {moving};
  ControlInput<S> in;
  in.self = self;
  in.messages = msgs;
  in.sensed_uavs = sensed;
  in.obstacles = obstacles;
  const auto run = [&](Algorithm a) {
    return Controller<S>(paper_params<S>(a), uav1<S>()).step(in);
  };
  const auto a1 = run(Algorithm::classic_apf), a2 = run(Algorithm::iapf),
             a3 = run(Algorithm::ref27), a4 = run(Algorithm::iapf_consensus);
  SECTION("A1: traditional APF, no inter-UAV field, no consensus") {
    CHECK(a1.inter_uav.isZero());
    CHECK(a1.consensus.isZero());
    FieldScales<S> sc;
    CHECK(a1.attractive.isApprox(
        classic_attractive_force(self.position, uav1<S>().target, paper_params<S>().classic, sc)
            .force));
  }
  SECTION("A2: the IAPF alone has the inter-UAV field but no consensus") {
    CHECK_FALSE(a2.inter_uav.isZero());
    CHECK(a2.consensus.isZero());
    CHECK(a2.repulsive.isApprox(a4.repulsive));
  }
  SECTION("A3: consensus, unweighted inter-UAV field, no repulsion from a moving obstacle") {
    CHECK(a3.consensus.isApprox(a4.consensus));
    CHECK(a3.inter_uav.isApprox(a4.inter_uav / 2.0));  // a_ij = 2 replaced by 1
    // "the dynamic obstacles are not considered in the repulsive potential field function"
    CHECK_FALSE(a4.repulsive.isZero());
    CHECK(a3.repulsive.isZero());
  }
  SECTION("a3_static_repulsion (ours): A3 repelling the moving obstacle, blind to its speed") {
    const auto a3s = run(Algorithm::ref27_static_repulsion);
    CHECK(a3s.consensus.isApprox(a3.consensus));
    CHECK(a3s.inter_uav.isApprox(a3.inter_uav));
    CHECK(a3s.repulsive.norm() > 0.0);
    CHECK(a3s.repulsive.norm() < a4.repulsive.norm());  // e^{v_o - rho} > e^{-rho}
  }
}

TEST_CASE("A3 repels static obstacles and ignores moving ones, their +infinity shell included",
          "[controller]") {
  using S = double;
  ControlInput<S> in;
  in.self.position = Vec3<S>(100, 300, 120);
  Obstacle<S> o;
  o.position = Vec3<S>(108, 300, 120);
  o.radius = 5;  // 3 m from the UAV: inside d_omax = 20 m
  const auto run = [&](Algorithm a, const Obstacle<S>& ob) {
    const std::vector<Obstacle<S>> obs = {ob};
    ControlInput<S> i = in;
    i.obstacles = obs;
    return Controller<S>(paper_params<S>(a), uav1<S>()).step(i);
  };
  // Static: A3 and its variant are the same law (Eq. 18's second line either way).
  const auto st3 = run(Algorithm::ref27, o), st3s = run(Algorithm::ref27_static_repulsion, o);
  CHECK_FALSE(st3.repulsive.isZero());
  CHECK(st3.repulsive == st3s.repulsive);
  // The same obstacle moving, and 1 m from the UAV (inside d_omin = 2 m: +infinity).
  o.velocity = Vec3<S>(0, 0.5, 0);
  o.position = Vec3<S>(106, 300, 120);
  const auto mv3 = run(Algorithm::ref27, o), mv3s = run(Algorithm::ref27_static_repulsion, o);
  CHECK_FALSE(mv3.barrier);
  CHECK(mv3.repulsive.isZero());
  CHECK(mv3s.barrier);  // the variant sees the shell as a static obstacle's
}

TEST_CASE("barrier normals that cancel leave the finite fields in command (docs/model.md, 2)",
          "[controller][degenerate]") {
  using S = double;
  const Controller<S> c(paper_params<S>(Algorithm::iapf), uav1<S>());
  ControlInput<S> in;
  in.self.position = Vec3<S>(100, 300, 120);
  Obstacle<S> left, right;
  left.radius = right.radius = 5;
  left.position = Vec3<S>(94, 300, 120);   // 1 m away: inside d_omin = 2 m
  right.position = Vec3<S>(106, 300, 120);  // the same on the other side: normals -x and +x
  const std::vector<Obstacle<S>> both = {left, right};
  in.obstacles = both;
  const ControlOutput<S> out = c.step(in);
  CHECK(out.barrier);
  REQUIRE(out.attractive.norm() > 0.0);
  REQUIRE(out.attractive.norm() < paper_params<S>().max_acceleration);
  CHECK(out.acceleration.isApprox(out.attractive + out.repulsive + out.inter_uav));
  // One barrier alone: the command is the acceleration limit along its normal.
  const std::vector<Obstacle<S>> one = {right};
  in.obstacles = one;
  const ControlOutput<S> single = c.step(in);
  CHECK(single.barrier);
  CHECK(single.acceleration.isApprox(Vec3<S>(-paper_params<S>().max_acceleration, 0, 0)));
}

TEST_CASE("A1 with the centre-line point pushes along x - x_op, the gradient (Eq. 9)",
          "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>(Algorithm::classic_apf);
  p.surface_point = SurfacePointRule::centre_line;
  const auto repulsion = [&](const Obstacle<S>& o, const Vec3<S>& x) {
    ControlInput<S> in;
    in.self.position = x;
    const std::vector<Obstacle<S>> obs = {o};
    in.obstacles = obs;
    return Vec3<S>(Controller<S>(p, uav1<S>()).step(in).repulsive / p.gains.gamma3);
  };
  const S d_o = p.classic.influence_distance;
  SECTION("cylinder side, where the centre line is not the surface normal") {
    Obstacle<S> cyl;
    cyl.shape = ObstacleShape::cylinder;
    cyl.radius = 10;
    cyl.height = 40;
    const Vec3<S> x(14, 0, 30);  // the line to x_o = (0, 0, 20) meets the side at (10, 0, 22.9)
    const SurfacePoint<S> sp = centre_line_surface_point(cyl, x);
    const Vec3<S> dir = (x - sp.point).normalized();
    // The surface normal there is (1, 0, 0), far from x - x_op: the old direction fails below.
    REQUIRE((sp.normal - dir).norm() > 0.5);
    const S d = (x - sp.point).norm();
    REQUIRE(d < d_o);
    // -grad of Eq. 8 at fixed x_op (the point held fixed, as the paper holds its gains fixed).
    const auto U = [&](const Vec3<S>& y) {
      return classic_repulsive_potential<S>((y - sp.point).norm(), p.classic);
    };
    iapf_test::check_gradient<S>(U, x, repulsion(cyl, x), std::min(d, d_o - d));
  }
  SECTION("sphere: x_op moves with x, and the force is the full gradient of Eq. 8") {
    Obstacle<S> sph;
    sph.position = Vec3<S>(5, -3, 40);
    sph.radius = 10;
    std::mt19937 rng(15);
    for (int k = 0; k < 50; ++k) {
      const S d = iapf_test::uniform<S>(rng, 0.5, 19.5);
      const Vec3<S> x = sph.position + (sph.radius + d) * iapf_test::random_direction<S>(rng);
      const auto U = [&](const Vec3<S>& y) {
        return classic_repulsive_potential<S>(centre_line_surface_point(sph, y).signed_distance,
                                              p.classic);
      };
      iapf_test::check_gradient<S>(U, x, repulsion(sph, x), std::min(d, d_o - d));
    }
  }
}

TEST_CASE("inside d_omin (+infinity, Eq. 16) only the barrier acts, at the acceleration limit",
          "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  p.max_acceleration = 50;
  const Controller<S> c(p, uav1<S>());
  Obstacle<S> sphere;
  sphere.position = Vec3<S>(0, 0, 100);
  sphere.radius = 10;
  const std::vector<Obstacle<S>> obstacles = {sphere};
  ControlInput<S> in;
  in.self.position = Vec3<S>(0, 0, 111);  // 1 m from the surface, inside d_omin = 2 m
  in.obstacles = obstacles;
  const ControlOutput<S> out = c.step(in);
  CHECK(out.barrier);
  CHECK(out.acceleration.isApprox(Vec3<S>(0, 0, 50)));
}

TEST_CASE("messages that are stale, unknown or not finite are ignored", "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  p.message_timeout = 0.5;
  const Controller<S> c(p, uav1<S>());
  std::vector<NeighbourMessage<S>> msgs = {
      message<S>(2, Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), 9.8),   // fresh
      message<S>(3, Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), 9.0),   // stale
      message<S>(4, Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), 10.0),  // not a neighbour
      message<S>(2, Vec3<S>(NAN, 0, 0), Vec3<S>(0, 0, 0), Vec3<S>(0, 0, 0), 10.0)};
  ControlInput<S> in;
  in.time = 10;
  in.self.position = Vec3<S>(1, 2, 3);
  in.messages = msgs;
  const ControlOutput<S> out = c.step(in);
  CHECK(out.messages_used == 1);
  CHECK(out.messages_ignored == 3);
  CHECK(out.messages_stale == 1);
  CHECK(out.messages_unlinked == 1);
  CHECK(out.messages_invalid == 1);
  CHECK(out.acceleration.allFinite());
}

TEST_CASE("configuration is validated once and every problem is named", "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  p.repulsive.q = 1.5;
  p.repulsive.d_max = 1;  // below d_min = 2
  p.gains.gamma2 = -1;
  UavSetup<S> u = uav1<S>();
  u.links.push_back({1, 2, 40});  // to itself
  const ConfigIssues issues = Controller<S>::validate(p, u);
  std::vector<std::string> paths;
  for (const auto& i : issues) paths.push_back(i.path);
  CHECK(std::find(paths.begin(), paths.end(), "controller.repulsive.q") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "controller.repulsive.d_max") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "controller.gains.gamma2") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "uav.links[2].neighbour") != paths.end());
  CHECK_THROWS_AS(Controller<S>(p, u), std::invalid_argument);
}

TEMPLATE_TEST_CASE("degenerate geometry gives finite, bounded commands", "[controller][degenerate]",
                   float, double) {
  using S = TestType;
  for (Algorithm a :
       {Algorithm::classic_apf, Algorithm::iapf, Algorithm::ref27, Algorithm::iapf_consensus}) {
    ControllerParams<S> p = paper_params<S>(a);
    p.inter_uav.inner_region = InnerRegion::barrier;
    p.max_acceleration = S(100);
    const UavSetup<S> setup = uav1<S>();
    const Controller<S> c(p, setup);
    Obstacle<S> sphere, cyl, dome;
    sphere.position = Vec3<S>(S(0), S(0), S(100));
    sphere.radius = S(10);
    cyl.shape = ObstacleShape::cylinder;
    cyl.position = Vec3<S>(S(50), S(0), S(0));
    cyl.radius = S(5);
    cyl.height = S(80);
    dome.shape = ObstacleShape::hemisphere;
    dome.position = Vec3<S>(S(-50), S(0), S(0));
    dome.radius = S(20);
    const std::vector<Obstacle<S>> obstacles = {sphere, cyl, dome};
    const std::vector<Vec3<S>> places = {
        setup.target,                                 // at the target (r^(q-1) and 1/rho singular)
        setup.target + Vec3<S>(S(40), S(0), S(0)),    // exactly d_uij from the target (rho = 0)
        sphere.position,                              // at an obstacle centre
        sphere.position + Vec3<S>(S(3), S(0), S(0)),  // inside an obstacle
        Vec3<S>(S(50), S(0), S(40)),                  // on a cylinder axis
        dome.position,                                // at the hemisphere's base centre
        Vec3<S>(S(1e7), S(-1e7), S(1e7))};            // very far away
    for (const Vec3<S>& x : places) {
      const std::vector<NeighbourMessage<S>> msgs = {
          message<S>(2, x, Vec3<S>::Zero(), Vec3<S>::Zero()),  // coincident neighbour
          message<S>(3, x + Vec3<S>(S(1e-6), S(0), S(0)), Vec3<S>::Zero(), Vec3<S>::Zero())};
      const std::vector<SensedUav<S>> sensed = {{2, x}, {3, msgs[1].state.position}, {-1, x}};
      ControlInput<S> in;
      in.self.position = x;
      in.messages = msgs;
      in.sensed_uavs = sensed;
      in.obstacles = obstacles;
      const ControlOutput<S> out = c.step(in);
      INFO("algorithm " << to_string(a) << " at " << x.transpose());
      CHECK(out.acceleration.allFinite());
      CHECK(out.acceleration.norm() <=
            p.max_acceleration * (S(1) + S(4) * std::numeric_limits<S>::epsilon()));
    }
  }
}

TEST_CASE("a non-finite own state gives a zero command and says so", "[controller][degenerate]") {
  const Controller<double> c(paper_params<double>(), uav1<double>());
  ControlInput<double> in;
  in.self.position = Vec3<double>(NAN, 0, 0);
  const ControlOutput<double> out = c.step(in);
  CHECK(out.invalid_state);
  CHECK(out.acceleration.isZero());
}

TEMPLATE_TEST_CASE(
    "invalid sensed obstacles are ignored exactly as validate(Obstacle) rejects them",
    "[controller][degenerate]", float, double) {
  using S = TestType;
  const Controller<S> c(paper_params<S>(), uav1<S>());
  Obstacle<S> good;
  good.position = Vec3<S>(S(110), S(300), S(100));
  good.radius = S(10);
  const S inf = std::numeric_limits<S>::infinity(), nan = std::numeric_limits<S>::quiet_NaN();
  std::vector<Obstacle<S>> bad;
  for (S r : {S(0), S(-1), nan, inf}) {
    Obstacle<S> o = good;
    o.radius = r;
    bad.push_back(o);
  }
  for (S h : {S(0), S(-2), nan, inf}) {
    Obstacle<S> o = good;
    o.shape = ObstacleShape::cylinder;
    o.height = h;
    bad.push_back(o);
  }
  for (int k = 0; k < 3; ++k)
    for (S v : {nan, inf, -inf}) {
      Obstacle<S> o = good;
      o.position[k] = v;
      bad.push_back(o);
      o = good;
      o.velocity[k] = v;
      bad.push_back(o);
    }
  {
    Obstacle<S> o = good;
    o.shape = static_cast<ObstacleShape>(7);
    bad.push_back(o);
  }
  AgentState<S> self;
  self.position = Vec3<S>(S(100), S(300), S(120));
  self.velocity = Vec3<S>(S(3), S(-3), S(0.5));
  const auto run = [&](const std::vector<Obstacle<S>>& obstacles) {
    ControlInput<S> in;
    in.self = self;
    in.obstacles = obstacles;
    return c.step(in);
  };
  const ControlOutput<S> reference = run({good});
  REQUIRE(reference.repulsive.norm() > 0);
  for (const Obstacle<S>& o : bad) {
    INFO("shape " << int(o.shape) << " radius " << o.radius << " height " << o.height << " at "
                  << o.position.transpose() << " v " << o.velocity.transpose());
    CHECK(!validate(o).empty());
    const ControlOutput<S> out = run({good, o});
    CHECK(out.acceleration == reference.acceleration);
    CHECK(out.repulsive == reference.repulsive);
  }
  // A sphere's or hemisphere's height is not checked (validate ignores it), and the step uses it.
  for (ObstacleShape shape : {ObstacleShape::sphere, ObstacleShape::hemisphere}) {
    Obstacle<S> o = good;
    o.shape = shape;
    Obstacle<S> odd = o;
    odd.height = nan;
    CHECK(validate(odd).empty());
    CHECK(run({odd}).acceleration == run({o}).acceleration);
  }
}

TEST_CASE("links are found whatever the order of links, messages and sensed UAVs", "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  UavSetup<S> sorted = uav1<S>();
  sorted.links = {{2, 2.0, 40.0}, {3, 0.5, 30.0}, {5, 1.5, 35.0}, {8, 3.0, 45.0}};
  UavSetup<S> shuffled = sorted;
  shuffled.links = {sorted.links[2], sorted.links[0], sorted.links[3], sorted.links[1]};
  const Controller<S> a(p, sorted), b(p, shuffled);
  AgentState<S> self;
  self.position = Vec3<S>(100, 300, 120);
  self.velocity = Vec3<S>(3, -3, 0.5);
  std::vector<NeighbourMessage<S>> msgs;
  std::vector<SensedUav<S>> sensed;
  const int ids[] = {2, 3, 5, 8, 9};  // 9 is not a neighbour
  for (int k = 0; k < 5; ++k) {
    const Vec3<S> x = self.position + Vec3<S>(10.0 + 7 * k, -5.0 * k, 3.0 * k - 4);
    msgs.push_back(message<S>(ids[k], x, Vec3<S>(3, -2.5 + k, 0), Vec3<S>(1.0 * k, 0, -1)));
    sensed.push_back({ids[k], x});
  }
  const auto run = [&](const Controller<S>& c, std::vector<int> order) {
    std::vector<NeighbourMessage<S>> m;
    std::vector<SensedUav<S>> s;
    for (int k : order) {
      m.push_back(msgs[k]);
      s.push_back(sensed[k]);
    }
    ControlInput<S> in;
    in.self = self;
    in.messages = m;
    in.sensed_uavs = s;
    return c.step(in);
  };
  const ControlOutput<S> ref = run(a, {0, 1, 2, 3, 4});
  CHECK(ref.messages_used == 4);
  CHECK(ref.messages_ignored == 1);
  // The same sums from the kernels, link by link.
  FieldScales<S> sc;
  Vec3<S> u_c = Vec3<S>::Zero(), f_uav = Vec3<S>::Zero();
  const auto own = formation_error<S>(self, sorted.formation_offset, Vec3<S>::Zero());
  for (int k = 0; k < 4; ++k) {
    const Link<S>& l = sorted.links[k];
    u_c += consensus_term(
        own, formation_error<S>(msgs[k].state, msgs[k].formation_offset, Vec3<S>::Zero()), l.weight,
        p.gains);
    f_uav += inter_uav_force(self.position, sensed[k].position, l.weight, l.expected_distance,
                             p.inter_uav, sc)
                 .force;
  }
  CHECK((ref.consensus - u_c).norm() <= 1e-12 * u_c.norm());
  CHECK((ref.inter_uav - f_uav).norm() <= 1e-12 * f_uav.norm());
  for (const auto& order : std::vector<std::vector<int>>{
           {4, 3, 2, 1, 0}, {2, 0, 4, 1, 3}, {1, 1, 0, 3, 2, 4}, {3, 2, 1, 0, 4}}) {
    for (const Controller<S>* c : {&a, &b}) {
      const ControlOutput<S> out = run(*c, order);
      // UAV 3's message twice: the copy is a duplicate (inbox.hpp); the consensus is the same.
      const bool repeats = order.size() == 6;
      CHECK(out.messages_used == 4u);
      CHECK(out.messages_duplicate == (repeats ? 1u : 0u));
      CHECK((out.consensus - ref.consensus).norm() <= 1e-12 * ref.consensus.norm());
      if (repeats) continue;  // UAV 3 is also sensed twice: its inter-UAV force counts twice
      CHECK((out.inter_uav - ref.inter_uav).norm() <= 1e-12 * ref.inter_uav.norm());
      CHECK((out.acceleration - ref.acceleration).norm() <= 1e-12 * ref.acceleration.norm());
    }
  }
}

TEST_CASE("more obstacles than one batch holds are all summed", "[controller]") {
  using S = double;
  ControllerParams<S> p = paper_params<S>();
  const Controller<S> c(p, uav1<S>());
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> u(-1, 1);
  AgentState<S> self;
  self.position = Vec3<S>(100, 300, 120);
  std::vector<Obstacle<S>> obstacles;
  Vec3<S> expected = Vec3<S>::Zero();
  FieldScales<S> sc;
  int in_range = 0;
  for (int k = 0; k < 45; ++k) {
    Obstacle<S> o;
    o.radius = 3;
    Vec3<S> dir(u(rng), u(rng), u(rng));
    dir.normalize();
    o.position = self.position + (o.radius + 2.5 + 20 * std::abs(u(rng))) * dir;  // some beyond
    if (k % 5 == 0) o.velocity = Vec3<S>(1, 0, 0);
    obstacles.push_back(o);
    const SurfacePoint<S> sp = closest_surface_point(o, self.position);
    if (sp.signed_distance > p.repulsive.d_max) continue;
    ++in_range;
    ObstacleView<S> view{sp.point, sp.normal, sp.signed_distance, o.geometric_centre(), o.speed()};
    expected += repulsive_force(self.position, uav1<S>().target, view, p.repulsive, sc).force;
  }
  REQUIRE(in_range > 20);  // more than one batch of 16
  ControlInput<S> in;
  in.self = self;
  in.obstacles = obstacles;
  const ControlOutput<S> out = c.step(in);
  CHECK_FALSE(out.barrier);
  CHECK((out.repulsive - expected).norm() <= 1e-9 * expected.norm());
}

namespace {

/// One step of a UAV 100 m from its target, beside a sphere, with one neighbour's message and one
/// sensed UAV: every field of Eq. 27 (or of the baseline) is active.
template <class S>
ControlOutput<S> busy_step(const Controller<S>& c) {
  AgentState<S> self;
  self.position = Vec3<S>(100, 300, 120);
  self.velocity = Vec3<S>(3, -3, S(0.5));
  const std::vector<NeighbourMessage<S>> msgs = {
      message<S>(2, Vec3<S>(85, 290, 90), Vec3<S>(S(3.5), S(-3.5), 0), Vec3<S>(-14, -14, 0))};
  const std::vector<SensedUav<S>> sensed = {{2, msgs[0].state.position}};
  Obstacle<S> sphere;
  sphere.position = Vec3<S>(110, 300, 100);
  sphere.radius = 10;
  const std::vector<Obstacle<S>> obstacles = {sphere};
  ControlInput<S> in;
  in.self = self;
  in.messages = msgs;
  in.sensed_uavs = sensed;
  in.obstacles = obstacles;
  return c.step(in);
}

}  // namespace

TEMPLATE_TEST_CASE("every parameter at either edge of the validated window gives a finite, "
                   "non-zero command",
                   "[controller][validation]", float, double) {
  // Issue 13, item 8: values that pass "finite and > 0" but overflow (a gain of 1.8e308, a length
  // unit of 5e-324) made every command zero. validate() now keeps parameters within
  // [kMinMagnitude, kMaxMagnitude]; this is the claim that the window is computable, one
  // parameter at a time at each edge, for each algorithm, in float and double.
  using S = TestType;
  struct Knob {
    const char* name;
    S& (*get)(ControllerParams<S>&);
  };
  const Knob knobs[] = {
      {"gamma1", [](ControllerParams<S>& p) -> S& { return p.gains.gamma1; }},
      {"gamma2", [](ControllerParams<S>& p) -> S& { return p.gains.gamma2; }},
      {"gamma3", [](ControllerParams<S>& p) -> S& { return p.gains.gamma3; }},
      {"switch_distance", [](ControllerParams<S>& p) -> S& { return p.attractive.switch_distance; }},
      {"classic.attractive_gain",
       [](ControllerParams<S>& p) -> S& { return p.classic.attractive_gain; }},
      {"classic.repulsive_gain", [](ControllerParams<S>& p) -> S& { return p.classic.repulsive_gain; }},
      {"classic.influence_distance",
       [](ControllerParams<S>& p) -> S& { return p.classic.influence_distance; }},
      {"length_unit", [](ControllerParams<S>& p) -> S& { return p.scales.length_unit; }},
      {"velocity_unit", [](ControllerParams<S>& p) -> S& { return p.scales.velocity_unit; }},
      {"force_limit", [](ControllerParams<S>& p) -> S& { return p.scales.force_limit; }},
      {"unlinked_weight", [](ControllerParams<S>& p) -> S& { return p.unlinked_weight; }},
      {"unlinked_distance", [](ControllerParams<S>& p) -> S& { return p.unlinked_distance; }},
      {"velocity_damping", [](ControllerParams<S>& p) -> S& { return p.velocity_damping; }},
      {"max_acceleration", [](ControllerParams<S>& p) -> S& { return p.max_acceleration; }},
      {"repulsive.d_min", [](ControllerParams<S>& p) -> S& { return p.repulsive.d_min; }},
      {"repulsive.d_max", [](ControllerParams<S>& p) -> S& { return p.repulsive.d_max; }},
      {"inter_uav.d_min", [](ControllerParams<S>& p) -> S& { return p.inter_uav.d_min; }},
      {"inter_uav.d_max", [](ControllerParams<S>& p) -> S& { return p.inter_uav.d_max; }},
      {"robust.cruise_speed", [](ControllerParams<S>& p) -> S& { return p.robust.cruise_speed; }},
      {"robust.approach_gain", [](ControllerParams<S>& p) -> S& { return p.robust.approach_gain; }},
      {"robust.velocity_gain", [](ControllerParams<S>& p) -> S& { return p.robust.velocity_gain; }},
      {"robust.max_acceleration",
       [](ControllerParams<S>& p) -> S& { return p.robust.max_acceleration; }},
  };
  int steps = 0, impossible = 0;
  const Algorithm algorithms[] = {Algorithm::classic_apf,    Algorithm::iapf,
                                  Algorithm::ref27,          Algorithm::ref27_static_repulsion,
                                  Algorithm::iapf_consensus, Algorithm::robust};
  for (Algorithm alg : algorithms)
    for (const Knob& k : knobs)
      for (double edge : {kMinMagnitude, kMaxMagnitude}) {
        ControllerParams<S> p = paper_params<S>();
        p.algorithm = alg;
        p.unlinked_weight = S(1);
        p.velocity_damping = S(0.5);
        k.get(p) = static_cast<S>(edge);
        INFO(to_string(alg) << ", " << k.name << " = " << edge);
        const std::string name = k.name;
        // d_min < d_max within the window: a d_min at the top or a d_max at the bottom edge
        // cannot be; everything else must validate.
        const bool d_min_top = edge == kMaxMagnitude && name.find("d_min") != std::string::npos;
        const bool d_max_bottom = edge == kMinMagnitude && name.find("d_max") != std::string::npos;
        if (d_min_top || d_max_bottom) {
          CHECK_FALSE(Controller<S>::validate(p, uav1<S>()).empty());
          ++impossible;
          continue;
        }
        REQUIRE(Controller<S>::validate(p, uav1<S>()).empty());
        const ControlOutput<S> out = busy_step(Controller<S>(p, uav1<S>()));
        CHECK(out.acceleration.allFinite());
        CHECK(out.acceleration.norm() > S(0));
        ++steps;
      }
  const int n_alg = static_cast<int>(sizeof algorithms / sizeof algorithms[0]);
  CHECK(impossible == n_alg * 4);
  CHECK(steps == n_alg * 22 * 2 - impossible);
}
