// Tests include/iapf/fields/attractive.hpp.
// The attractive field, Eq. 12-15: Eq. 13 is minus the gradient of Eq. 12; the gains of Eq. 14.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/fields/attractive.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using namespace iapf_test;

TEMPLATE_TEST_CASE(
    "attractive force (Eq. 13) is minus the gradient of Eq. 12 on both sides of d_uij",
    "[fields][gradient]", float, double) {
  using S = TestType;
  std::mt19937 rng(12);
  AttractiveParams<S> p;
  p.switch_distance = S(40);
  FieldScales<S> sc;
  sc.force_limit = std::numeric_limits<S>::max();  // compare the uncapped field
  int inside = 0, outside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3<S> target(uniform<S>(rng, -50, 50), uniform<S>(rng, -50, 50),
                         uniform<S>(rng, 0, 100));
    const S r = uniform<S>(rng, 0.5, 150);
    const S margin = std::abs(r - p.switch_distance);
    if (margin < S(0.5)) continue;  // stay clear of the branch switch by far more than h
    const Vec3<S> x = target + r * random_direction<S>(rng);
    const S alpha = attractive_gain(r, p, sc.exponent_cap);
    const auto U = [&](const Vec3<S>& y) { return attractive_potential(y, target, alpha); };
    const FieldForce<S> f = attractive_force(x, target, p, sc);
    REQUIRE_FALSE(f.barrier);
    check_gradient<S>(U, x, f.force, std::min(r, margin));
    (r < p.switch_distance ? inside : outside)++;
  }
  CHECK(inside > 100);
  CHECK(outside > 100);
}

TEST_CASE("attractive gains follow Eq. 14: 1 + e^(-1/rho) inside d_uij, 1 + e^(1/rho) outside",
          "[fields]") {
  AttractiveParams<double> p;
  p.switch_distance = 40;
  CHECK(attractive_gain(30.0, p, 30.0) == Approx(1 + std::exp(-1.0 / 10)));
  CHECK(attractive_gain(50.0, p, 30.0) == Approx(1 + std::exp(1.0 / 10)));
  // rho -> 0: e^{1/rho} overflows in the paper; here it is capped at e^cap, still finite.
  CHECK(attractive_gain(40.0, p, 30.0) == Approx(1 + std::exp(30.0)));
  CHECK(attractive_gain(40.0 - 1e-12, p, 30.0) == Approx(1 + std::exp(-30.0)));
}
