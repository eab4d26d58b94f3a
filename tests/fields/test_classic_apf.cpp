// Tests include/iapf/fields/classic_apf.hpp.
// The traditional APF of A1, Eq. 6-9: Eq. 7 and 9 are minus the gradients of Eq. 6 and 8.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/fields/classic_apf.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using namespace iapf_test;

TEMPLATE_TEST_CASE("classic APF forces (Eq. 7, 9) are minus the gradients of Eq. 6, 8",
                   "[fields][gradient]", float, double) {
  using S = TestType;
  std::mt19937 rng(7);
  ClassicApfParams<S> p;
  p.attractive_gain = S(0.7);
  p.repulsive_gain = S(3);
  p.influence_distance = S(20);
  FieldScales<S> sc;
  sc.force_limit = std::numeric_limits<S>::max();  // compare the uncapped field
  const Vec3<S> centre(S(10), S(-5), S(30));
  const S radius = S(8);
  for (int k = 0; k < 2000; ++k) {
    const Vec3<S> target(uniform<S>(rng, -50, 50), uniform<S>(rng, -50, 50),
                         uniform<S>(rng, 0, 60));
    const S d = uniform<S>(rng, 0.3, 19.5);
    const Vec3<S> n = random_direction<S>(rng);
    const Vec3<S> x = centre + (radius + d) * n;
    const FieldForce<S> fa = classic_attractive_force(x, target, p, sc);
    check_gradient<S>([&](const Vec3<S>& y) { return classic_attractive_potential(y, target, p); },
                      x, fa.force, std::max(S(1), (x - target).norm()));
    const auto U = [&](const Vec3<S>& y) {
      return classic_repulsive_potential((y - centre).norm() - radius, p);
    };
    const FieldForce<S> fr = classic_repulsive_force(d, n, p, sc);
    check_gradient<S>(U, x, fr.force, std::min(d, p.influence_distance - d));
  }
}
