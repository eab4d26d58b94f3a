// Tests include/iapf/dynamics.hpp.
// The UAV model: |v| <= v_max (Eq. 1) and the semi-implicit Euler step (Eq. 2).
#include <catch2/catch.hpp>

#include "iapf/dynamics.hpp"

using namespace iapf;

TEST_CASE("the integrator holds |v| <= v_max (Eq. 1) and is semi-implicit Euler (Eq. 2)",
          "[dynamics]") {
  DynamicsParams<double> p;
  p.max_speed = 10;
  AgentState<double> s;
  s.velocity = Vec3<double>(3, 0, 0);
  const AgentState<double> a = integrate(s, Vec3<double>(0, 20, 0), 0.1, p);
  CHECK(a.velocity.isApprox(Vec3<double>(3, 2, 0)));
  CHECK(a.position.isApprox(0.1 * a.velocity));  // x+ uses v+
  const AgentState<double> b = integrate(s, Vec3<double>(1e6, 0, 0), 0.1, p);
  CHECK(b.velocity.norm() == Approx(10.0));
}
