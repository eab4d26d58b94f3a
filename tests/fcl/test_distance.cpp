// Tests of include/iapf/fcl/distance.hpp: closest_surface_point_fcl against the closed form (and
// through it the independent long-double reference of tests/support/obstacle_reference.hpp), in
// every region, for extreme coordinates, and as the Controller's distance policy.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/fcl/distance.hpp"
#include "support/diamond_uav.hpp"
#include "support/obstacle_reference.hpp"

using namespace iapf_test;  // NOLINT: the reference geometry is this file's vocabulary

// =============================================================================================
// closest_surface_point_fcl

TEMPLATE_TEST_CASE(
    "closest_surface_point_fcl equals closest_surface_point in every region of "
    "every shape",
    "[obstacles][fcl]", float, double) {
  using S = TestType;
  const auto seen = for_random_points<S>(kSeed + 5, [&](const Obstacle<S>& o, const Vec3<S>& p) {
    const SurfacePoint<S> a = iapf::closest_surface_point(o, p);
    const SurfacePoint<S> f = iapf::closest_surface_point_fcl(o, p);
    const L unit = L(eps<S>()) * scale_of(o, p);
    const L tol = 16 * unit;
    INFO(describe(o, p) << " region " << region_name(region_of(o, wide(p))) << " d "
                        << a.signed_distance);
    REQUIRE(all_finite(f));
    CHECK(std::fabs(f.normal.norm() - S(1)) <= 4 * eps<S>());
    if (a.signed_distance <= iapf::detail::tiny_length<S>()) {
      // Inside, on or within tiny_length of the surface: FCL proves no separation (or the normal
      // would be ill-defined) and the closed form answers, bit for bit.
      if (a.signed_distance < S(0)) {
        CHECK(f.signed_distance == a.signed_distance);
        CHECK(f.point == a.point);
        CHECK(f.normal == a.normal);
      }
      return;
    }
    // Outside the nearest point is unique and 1-Lipschitz in p: both within tol of it.
    const L e_sd = std::fabs(L(f.signed_distance) - L(a.signed_distance));
    const L e_pt = (wide(f.point) - wide(a.point)).norm();
    CHECK(e_sd <= tol);
    CHECK(e_pt <= tol);
    // FCL's normal is (p - point)/|p - point|: its direction error is the point error over the
    // distance.
    const L d = a.signed_distance;
    CHECK((wide(f.normal) - wide(a.normal)).norm() <= 4 * tol / d + 4 * L(eps<S>()));
  });
  require_coverage(seen);
}

TEMPLATE_TEST_CASE("closest_surface_point_fcl stays finite for huge and extreme coordinates",
                   "[fcl]", float, double) {
  using S = TestType;
  check_extreme_points<S>(
      [](const Obstacle<S>& o, const Vec3<S>& p) { return iapf::closest_surface_point_fcl(o, p); });
}

TEST_CASE("the FCL query and the distance policies are noexcept", "[fcl]") {
  const Obstacle<double> o;
  const Vec3<double> p = Vec3<double>::Zero();
  STATIC_REQUIRE(noexcept(iapf::closest_surface_point_fcl(o, p)));
  STATIC_REQUIRE(noexcept(iapf::FclDistance{}.closest(o, p)));
  STATIC_REQUIRE(noexcept(iapf::SelectableDistance{}.closest(o, p)));
}

namespace {
using namespace iapf;  // NOLINT
}  // namespace

TEST_CASE("every surface-point rule and distance backend gives the kernels' repulsion",
          "[controller]") {
  using S = double;
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  Obstacle<S> cyl, dome, ball;
  cyl.shape = ObstacleShape::cylinder;
  cyl.position = Vec3<S>(0, 0, 0);
  cyl.radius = 10;
  cyl.height = 80;
  dome.shape = ObstacleShape::hemisphere;
  dome.position = Vec3<S>(0, 0, 0);
  dome.radius = 30;
  ball.position = Vec3<S>(0, 0, 50);
  ball.radius = 12;
  ball.velocity = Vec3<S>(1, 2, 0);
  for (SurfacePointRule rule : {SurfacePointRule::closest_point, SurfacePointRule::centre_line})
    for (DistanceBackend backend : {DistanceBackend::closed_form, DistanceBackend::fcl}) {
      ControllerParams<S> p = paper_params<S>();
      p.surface_point = rule;
      p.scales.length_unit = 10;
      p.scales.velocity_unit = 2;
      const Controller<S, SelectableDistance> c(p, uav1<S>(), SelectableDistance{backend});
      RepulsiveParams<S> rp = p.repulsive;
      rp.d_min /= 10;
      rp.d_max /= 10;
      int checked = 0;
      for (int k = 0; k < 300; ++k) {
        const Obstacle<S>& o = k % 3 == 0 ? cyl : (k % 3 == 1 ? dome : ball);
        const Vec3<S> x = o.geometric_centre() + Vec3<S>(45 * u(rng), 45 * u(rng), 45 * u(rng));
        const SurfacePoint<S> sp =
            rule == SurfacePointRule::centre_line
                ? centre_line_surface_point(o, x)
                : (backend == DistanceBackend::fcl ? closest_surface_point_fcl(o, x)
                                                   : closest_surface_point(o, x));
        if (!(sp.signed_distance > p.repulsive.d_min && sp.signed_distance <= p.repulsive.d_max))
          continue;
        ObstacleView<S> view;
        view.surface_point = sp.point / 10;
        view.normal = sp.normal;
        view.distance = sp.signed_distance / 10;
        view.centre = o.geometric_centre() / 10;
        view.speed = o.speed() / 2;
        const Vec3<S> expected =
            repulsive_force(Vec3<S>(x / 10), Vec3<S>(uav1<S>().target / 10), view, rp, p.scales)
                .force;
        const std::vector<Obstacle<S>> obstacles = {o};
        ControlInput<S> in;
        in.self.position = x;
        in.obstacles = obstacles;
        const ControlOutput<S> out = c.step(in);
        INFO("rule " << int(rule) << " backend " << int(backend) << " x " << x.transpose());
        CHECK((out.repulsive - expected).norm() <= 1e-9 * expected.norm());
        ++checked;
      }
      CHECK(checked > 30);
    }
}

