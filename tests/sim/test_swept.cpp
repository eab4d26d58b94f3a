// Tests include/iapf/sim/swept.hpp: the closest approach over one step, which the simulator uses
// to see contacts between two samples (issue 13, item 2). The kernels are checked against dense
// sampling of the same path; the simulator's use of them against the all-pairs reference.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iapf/all.hpp>
#include <random>
#include <vector>

#include "support/crowded_scenario.hpp"
#include "support/same_bits.hpp"

using namespace iapf;
using namespace iapf_test;

namespace {

/// min over 20 001 evenly spaced points of the path: the reference. Between two samples the
/// signed distance (1-Lipschitz) can dip below the sampled minimum by at most half the spacing.
template <class F>
double sampled_minimum(F&& f, double& at) {
  constexpr int kSamples = 20000;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= kSamples; ++k) {
    const double s = double(k) / kSamples;
    const double d = f(s);
    if (d < best) {
      best = d;
      at = s;
    }
  }
  return best;
}

Obstacle<double> body(ObstacleShape shape, Vec3<double> c, double r, double h = 0) {
  Obstacle<double> o;
  o.shape = shape;
  o.position = c;
  o.radius = r;
  o.height = h;
  return o;
}

ObstacleTrack<double> still(const Obstacle<double>& o) {
  ObstacleTrack<double> t;
  t.body = o;
  return t;
}

}  // namespace

TEST_CASE("two UAVs passing head-on between samples: the closest approach is 0, at mid-step",
          "[swept]") {
  // 5 m apart, then 15 m apart the other way: they met at s = 0.25.
  const Approach<double> a = closest_approach(Vec3<double>(-5, 0, 0), Vec3<double>(15, 0, 0));
  CHECK(a.start == 5);
  CHECK(a.end == 15);
  CHECK(a.distance == 0);
  CHECK(a.fraction == 0.25);
  // Offset by 1 m sideways: the closest approach is that offset.
  const Approach<double> b = closest_approach(Vec3<double>(-5, 1, 0), Vec3<double>(15, 1, 0));
  CHECK(b.distance == Approx(1).epsilon(1e-15));
  // Receding: the closest point is the start; flying in parallel: constant.
  CHECK(closest_approach(Vec3<double>(3, 4, 0), Vec3<double>(6, 8, 0)).distance == 5);
  CHECK(closest_approach(Vec3<double>(3, 4, 0), Vec3<double>(6, 8, 0)).fraction == 0);
  CHECK(closest_approach(Vec3<double>(0, 2, 0), Vec3<double>(0, 2, 0)).distance == 2);
}

TEST_CASE("a segment through a sphere reaches -R, and the cull skips a path whose box is far",
          "[swept]") {
  const ObstacleTrack<double> s = still(body(ObstacleShape::sphere, {105, 0, 20}, 1));
  const auto a = swept_clearance(s, 10.0, 11.0, Vec3<double>(100, 0, 20),
                                 Vec3<double>(110, 0, 20), 0.0);
  REQUIRE(a);
  CHECK(a->start == 4);
  CHECK(a->end == 4);
  CHECK(a->distance == -1);
  CHECK(a->fraction == 0.5);
  // 3 m beside it: the boxes are 2 m apart, farther than `within` = 1 m.
  CHECK_FALSE(swept_clearance(s, 10.0, 11.0, Vec3<double>(100, 3, 20), Vec3<double>(110, 3, 20),
                              1.0));
  const auto near = swept_clearance(s, 10.0, 11.0, Vec3<double>(100, 3, 20),
                                    Vec3<double>(110, 3, 20), 2.5);
  REQUIRE(near);
  CHECK(near->distance == Approx(2).epsilon(1e-14));
}

TEST_CASE("cylinders and hemispheres: the swept minimum equals the densely sampled one",
          "[swept][property]") {
  std::mt19937_64 g(2026);
  std::uniform_real_distribution<double> u(-12, 12);
  int crossing = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const bool cylinder = trial % 2 == 0;
    const Obstacle<double> o = cylinder ? body(ObstacleShape::cylinder, {0, 0, -4}, 3, 8)
                                        : body(ObstacleShape::hemisphere, {0, 0, -1}, 5);
    const Vec3<double> p0(u(g), u(g), u(g)), p1(u(g), u(g), u(g));
    const auto a = swept_clearance(still(o), 0.0, 1.0, p0, p1,
                                   std::numeric_limits<double>::infinity());
    REQUIRE(a);
    double at = 0;
    const double ref = sampled_minimum(
        [&](double s) { return closest_surface_point(o, Vec3<double>(p0 + s * (p1 - p0))).signed_distance; },
        at);
    const double spacing = (p1 - p0).norm() / 20000;
    INFO("trial " << trial << (cylinder ? " cylinder" : " hemisphere"));
    // Never above the sampled minimum (beyond rounding), never below it by more than the
    // distance can fall between two samples.
    CHECK(a->distance <= ref + 1e-12);
    CHECK(a->distance >= ref - 0.5 * spacing - 1e-12);
    CHECK(a->start == closest_surface_point(o, p0).signed_distance);
    CHECK(a->end == closest_surface_point(o, p1).signed_distance);
    if (a->distance < 0 && a->start > 0 && a->end > 0) ++crossing;
  }
  CHECK(crossing > 20);  // the trials include paths through the body with both ends outside
}

TEST_CASE("a moving sphere that sweeps across a hovering UAV between samples is a contact",
          "[swept]") {
  ObstacleTrack<double> t;
  t.body = body(ObstacleShape::sphere, {-10, 0, 0}, 1);
  t.moving = true;
  t.end = Vec3<double>(30, 0, 0);
  t.speed = 20;  // [m/s]: x = -10 at t = 0, +10 at t = 1
  const Vec3<double> p(0, 0.5, 0);
  const auto a = swept_clearance(t, 0.0, 1.0, p, p, 0.0);
  REQUIRE(a);
  CHECK(a->start == Approx(std::sqrt(100.25) - 1).epsilon(1e-14));  // both ends 9 m clear
  CHECK(a->end == a->start);
  CHECK(a->distance == Approx(-0.5).epsilon(1e-14));
  CHECK(a->fraction == Approx(0.5).epsilon(1e-14));
  // The same sphere reaching the end of its track, x = 0, at t = 0.5, while the UAV flies off at
  // 10 m/s in y: the distance is |(20 t - 10, 0.5 + 10 t)| - 1 until then, smallest at t = 0.39
  // (sqrt(24.2) - 1), and grows after. One straight relative path over the whole step would give
  // 105 / sqrt(200) - 1 = 6.42 m instead.
  t.end = Vec3<double>(0, 0, 0);
  const auto b =
      swept_clearance(t, 0.0, 1.0, Vec3<double>(0, 0.5, 0), Vec3<double>(0, 10.5, 0), 100.0);
  REQUIRE(b);
  CHECK(b->start == Approx(std::sqrt(100.25) - 1).epsilon(1e-14));
  CHECK(b->end == Approx(9.5).epsilon(1e-14));
  CHECK(b->distance == Approx(std::sqrt(24.2) - 1).epsilon(1e-12));
  CHECK(b->fraction == Approx(0.39).epsilon(1e-9));
}
