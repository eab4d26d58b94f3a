// Tests include/iapf/types.hpp.
// The magnitude limits detail::saturate and detail::saturate_fast.
#include <catch2/catch.hpp>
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
