// Tests include/iapf/fields/inter_uav.hpp.
// The inter-UAV field, Eq. 21-24: Eq. 22 is minus the gradient of Eq. 21 in both branches; the
// literal and deviation readings; below d_umin.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/fields/inter_uav.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using namespace iapf_test;

TEMPLATE_TEST_CASE("inter-UAV force (Eq. 22) is minus the gradient of Eq. 21 in both branches",
                   "[fields][gradient]", float, double) {
  using S = TestType;
  std::mt19937 rng(11);
  FieldScales<S> sc;
  sc.force_limit = std::numeric_limits<S>::max();  // compare the uncapped field
  for (InterUavAttraction mode : {InterUavAttraction::literal, InterUavAttraction::deviation}) {
    InterUavParams<S> p;
    p.d_min = S(2);
    p.d_max = S(100);
    p.attraction = mode;
    int attract = 0, repel = 0;
    for (int k = 0; k < 2000; ++k) {
      const S d_expected = uniform<S>(rng, 10, 60);
      const S weight = uniform<S>(rng, 0.5, 3);
      const S d = uniform<S>(rng, 2.5, 99.5);
      const S margin = std::min({std::abs(d - d_expected), d - p.d_min, p.d_max - d});
      if (margin < S(0.3)) continue;
      const Vec3<S> xj(uniform<S>(rng, -100, 100), uniform<S>(rng, -100, 100),
                       uniform<S>(rng, 0, 100));
      const Vec3<S> xi = xj + d * random_direction<S>(rng);
      const S rho = inter_uav_rho(d, d_expected);
      const S gain = d > d_expected ? inter_uav_attraction_gain(rho, sc.exponent_cap)
                                    : inter_uav_repulsion_gain(rho, sc.exponent_cap);
      const auto U = [&](const Vec3<S>& y) {
        return inter_uav_potential((y - xj).norm(), weight, d_expected, gain, p);
      };
      const FieldForce<S> f = inter_uav_force(xi, xj, weight, d_expected, p, sc);
      check_gradient<S>(U, xi, f.force, margin);
      (d > d_expected ? attract : repel)++;
    }
    CHECK(attract > 100);
    CHECK(repel > 100);
  }
}

TEST_CASE("Eq. 22 as printed does not vanish just above d_uij, the deviation form does",
          "[fields]") {
  InterUavParams<double> p;
  p.d_min = 2;
  p.d_max = 100;
  FieldScales<double> sc;
  const Vec3<double> xj(0, 0, 0), xi(40.001, 0, 0);
  p.attraction = InterUavAttraction::literal;
  // -a alpha (x_i - x_j) with alpha ~ 2: about 2 * 2 * 40 = 160 towards j.
  CHECK(inter_uav_force(xi, xj, 2.0, 40.0, p, sc).force.x() ==
        Approx(-2 * (1 + std::exp(0.001)) * 40.001));
  p.attraction = InterUavAttraction::deviation;
  CHECK(std::abs(inter_uav_force(xi, xj, 2.0, 40.0, p, sc).force.x()) < 0.01);
}

TEST_CASE("below d_umin the inter-UAV field is zero as printed, or a barrier if chosen",
          "[fields]") {
  InterUavParams<double> p;
  p.d_min = 5;
  FieldScales<double> sc;
  const Vec3<double> xi(1, 0, 0), xj(0, 0, 0);
  auto f = inter_uav_force(xi, xj, 2.0, 40.0, p, sc);
  CHECK_FALSE(f.barrier);
  CHECK(f.force.isZero());
  p.inner_region = InnerRegion::barrier;
  f = inter_uav_force(xi, xj, 2.0, 40.0, p, sc);
  CHECK(f.barrier);
  CHECK(f.force.isApprox(Vec3<double>(1, 0, 0)));
  // Coincident UAVs: a fixed direction, never NaN.
  f = inter_uav_force(xj, xj, 2.0, 40.0, p, sc);
  CHECK(f.barrier);
  CHECK(f.force.allFinite());
  CHECK(f.force.norm() == Approx(1.0));
}
