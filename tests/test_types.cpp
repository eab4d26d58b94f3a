// Tests include/iapf/types.hpp.
// The magnitude limits detail::saturate and detail::saturate_fast, and the exact squared
// threshold of a distance test.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/types.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using namespace iapf_test;

TEMPLATE_TEST_CASE("saturate_fast returns what saturate returns", "[fields]", float, double) {
  using S = TestType;
  std::mt19937 rng(31);
  const S inf = std::numeric_limits<S>::infinity();
  const S big = std::numeric_limits<S>::max();
  for (S limit : {S(1e-3), S(1), S(1e6), big, inf}) {
    const S scale = limit < big / S(4) ? limit : S(1e30);
    for (int k = 0; k < 2000; ++k) {
      const Vec3<S> v = uniform<S>(rng, 0, 2) * scale * random_direction<S>(rng);
      const Vec3<S> a = detail::saturate(v, limit), b = detail::saturate_fast(v, limit);
      CHECK((a - b).norm() <= S(4) * std::numeric_limits<S>::epsilon() * a.norm());
    }
    const S nan = std::numeric_limits<S>::quiet_NaN();
    for (const Vec3<S>& v :
         {Vec3<S>(inf, 0, 0), Vec3<S>(nan, 1, 2), Vec3<S>(big, big, -big), Vec3<S>(0, 0, 0)}) {
      const Vec3<S> a = detail::saturate(v, limit), b = detail::saturate_fast(v, limit);
      CHECK(a == b);
    }
  }
}

TEMPLATE_TEST_CASE("smallest_square_with_root_at_least is the exact threshold of sqrt(x) >= t",
                   "[types]", float, double) {
  using S = TestType;
  const S inf = std::numeric_limits<S>::infinity();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> decade(-30.0, 30.0);
  for (int i = 0; i < 20000; ++i) {
    const S t = static_cast<S>(std::pow(10.0, decade(rng)));
    const S x = detail::smallest_square_with_root_at_least(t);
    INFO("t = " << t << ", x = " << x);
    REQUIRE(std::sqrt(x) >= t);                                // x qualifies...
    REQUIRE_FALSE(std::sqrt(std::nextafter(x, S(0))) >= t);  // ...and nothing below it does
  }
  // Where t * t overflows, only +infinity has a root that large; t <= 0: every x >= 0.
  CHECK(detail::smallest_square_with_root_at_least(std::numeric_limits<S>::max()) == inf);
  CHECK(detail::smallest_square_with_root_at_least(inf) == inf);
  CHECK(detail::smallest_square_with_root_at_least(S(0)) == S(0));
  CHECK(detail::smallest_square_with_root_at_least(S(-3)) == S(0));
  CHECK(std::isnan(
      detail::smallest_square_with_root_at_least(std::numeric_limits<S>::quiet_NaN())));
}
