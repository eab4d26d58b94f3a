// Every force of the paper is the negative gradient of its potential (gains held fixed, as the
// paper differentiates): Eq. 7 of Eq. 6, Eq. 9 of Eq. 8, Eq. 13 of Eq. 12, Eq. 17 of Eq. 16,
// Eq. 22 of Eq. 21. Checked by central differences at random points in every branch, in float
// and double.
//
// Tolerance: with step h = eps^(1/3) L (L = distance from the point to the nearest branch boundary
// or singularity), truncation and rounding errors of the central difference are both of order
// eps^(2/3) |U| / L. The kernels' potentials are power laws in d of order at most 4 (1/d^2 times
// 1/d^2 terms) whose third derivative is at most ~5*6*7/6 = 35 |U| / L^3 relative; with a margin
// for the float evaluation of U itself we allow 200 eps^(2/3) (|U| / L + |F|).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "iapf/fields/attractive.hpp"
#include "iapf/fields/classic_apf.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"
#include "iapf/num_diff.hpp"

using namespace iapf;

namespace {

template <class S>
S gradient_tolerance(S potential, S force_norm, S scale) {
  const S eps23 = std::pow(std::numeric_limits<S>::epsilon(), S(2) / S(3));
  return S(200) * eps23 * (std::abs(potential) / scale + force_norm);
}

template <class S>
Vec3<S> random_direction(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3<S> v;
  do {
    v = Vec3<S>(S(n(rng)), S(n(rng)), S(n(rng)));
  } while (v.norm() < S(1e-3));
  return v.normalized();
}

template <class S>
S uniform(std::mt19937& rng, double lo, double hi) {
  return S(std::uniform_real_distribution<double>(lo, hi)(rng));
}

// Checks F == -grad U at x with tolerance from the scalar type; returns false with a message.
template <class S, class U>
void check_gradient(U&& potential, const Vec3<S>& x, const Vec3<S>& force, S scale) {
  const S h = central_difference_step(scale);
  const Vec3<S> num = -numerical_gradient<S>(potential, x, h);
  const S tol = gradient_tolerance(potential(x), force.norm(), scale);
  INFO("x = " << x.transpose() << "  force = " << force.transpose()
              << "  -grad U = " << num.transpose() << "  tol = " << tol);
  CHECK((force - num).norm() <= tol);
}

}  // namespace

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

TEMPLATE_TEST_CASE("repulsive force (Eq. 17) is minus the gradient of Eq. 16 with beta fixed",
                   "[fields][gradient]", float, double) {
  using S = TestType;
  std::mt19937 rng(3);
  FieldScales<S> sc;
  sc.force_limit = std::numeric_limits<S>::max();  // compare the uncapped field
  // A sphere obstacle: d(x) = |x - c| - R and x_op the closest point, the case in which grad d is
  // exactly the outward normal of the kernel.
  const Vec3<S> c(S(0), S(0), S(50));
  const S R = S(10);
  for (bool moving : {false, true}) {
    for (S q : {S(0.2), S(0.5), S(0.9)}) {
      RepulsiveParams<S> p;
      p.d_min = S(2);
      p.d_max = S(20);
      p.q = q;
      for (int k = 0; k < 500; ++k) {
        const Vec3<S> target = c + uniform<S>(rng, 25, 200) * random_direction<S>(rng);
        const S d = uniform<S>(rng, 2.3, 19.7);
        const Vec3<S> n = random_direction<S>(rng);
        const Vec3<S> x = c + (R + d) * n;
        ObstacleView<S> o;
        o.surface_point = c + R * n;
        o.normal = n;
        o.distance = d;
        o.centre = c;
        o.speed = moving ? S(0.8) : S(0);
        const S theta = planning_angle(x, target, c);
        const S beta = repulsive_gain(theta, o.speed, d, p, sc.exponent_cap);
        const auto U = [&](const Vec3<S>& y) {
          return repulsive_potential((y - c).norm() - R, (y - target).norm(), beta, p);
        };
        const FieldForce<S> f = repulsive_force(x, target, o, p, sc);
        REQUIRE_FALSE(f.barrier);
        const S scale = std::min({d - p.d_min, p.d_max - d, (x - target).norm()});
        check_gradient<S>(U, x, f.force, scale);
      }
    }
  }
}

TEST_CASE(
    "repulsive gain follows Eq. 18: the obstacle speed enters only when theta > 0 and v_o > 0",
    "[fields]") {
  RepulsiveParams<double> p;
  p.d_min = 2;
  p.d_max = 20;
  const double theta = 0.5, d = 5, rho = d - p.d_min;
  CHECK(repulsive_gain(theta, 0.0, d, p, 30.0) == Approx(1 + theta * std::exp(-rho)));
  CHECK(repulsive_gain(theta, 1.5, d, p, 30.0) == Approx(1 + theta * std::exp(1.5 - rho)));
  CHECK(repulsive_gain(0.0, 1.5, d, p, 30.0) == Approx(1.0));
  p.use_obstacle_speed = false;  // baseline A3
  CHECK(repulsive_gain(theta, 1.5, d, p, 30.0) == Approx(1 + theta * std::exp(-rho)));
}

TEST_CASE("planning angle (Eq. 20) equals the law-of-cosines arccos", "[fields]") {
  std::mt19937 rng(5);
  for (int k = 0; k < 1000; ++k) {
    const Vec3<double> x = 100 * random_direction<double>(rng);
    const Vec3<double> t = 100 * random_direction<double>(rng) + Vec3<double>(0, 0, 30);
    const Vec3<double> o = 100 * random_direction<double>(rng) - Vec3<double>(0, 20, 0);
    const double a = (x - t).norm(), b = (x - o).norm(), c = (t - o).norm();
    const double literal = std::acos(std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0));
    CHECK(planning_angle(x, t, o) == Approx(literal).margin(1e-6));
  }
  // Degenerate: UAV at the target or at the obstacle centre.
  CHECK(planning_angle(Vec3<double>(1, 2, 3), Vec3<double>(1, 2, 3), Vec3<double>(0, 0, 0)) == 0);
}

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

TEST_CASE("inside d_omin the repulsive potential is +infinity and the kernel reports a barrier",
          "[fields]") {
  RepulsiveParams<double> p;
  FieldScales<double> sc;
  ObstacleView<double> o;
  o.normal = Vec3<double>(0, 1, 0);
  for (double d : {p.d_min, 0.5 * p.d_min, 0.0, -3.0}) {
    o.distance = d;
    const auto f = repulsive_force(Vec3<double>(0, 0, 0), Vec3<double>(100, 0, 0), o, p, sc);
    CHECK(f.barrier);
    CHECK(f.force.isApprox(o.normal));
    CHECK(std::isinf(repulsive_potential(d, 100.0, 1.0, p)));
  }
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

// --- Fast paths of the control step (issue 4): each must agree with the plain kernel. ---

namespace {

// Distance from a to b in units in the last place of b.
double ulps(double a, double b) {
  const double u =
      std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / u;
}

}  // namespace

TEST_CASE("atan2_upper is within 2 ulp (4.5e-16 rad) of std::atan2 on [0, pi]", "[fields]") {
  double worst_abs = 0, worst_ulp = 0;
  const auto check = [&](double y, double x) {
    const double fast = detail::atan2_upper(y, x), ref = std::atan2(y, x);
    worst_abs = std::max(worst_abs, std::abs(fast - ref));
    worst_ulp = std::max(worst_ulp, ref == 0 ? (fast == 0 ? 0.0 : 1e300) : ulps(fast, ref));
  };
  // Dense sweep of the half circle at two radii.
  const int n = 400000;
  for (int i = 0; i <= n; ++i) {
    const double t = M_PI * i / n;
    check(std::sin(t), std::cos(t));
    check(3e5 * std::sin(t), 3e5 * std::cos(t));
  }
  // Angles from 1e-300 rad up to 1 rad away from 0, pi/2 and pi, and tiny ratios.
  for (double e = 1e-300; e < 1; e *= 1.05) {
    for (double c : {0.0, M_PI / 2, M_PI})
      for (double s : {-1.0, 1.0}) {
        const double t = c + s * e;
        if (t >= 0 && t <= M_PI) check(std::sin(t), std::cos(t));
      }
    check(e, 1.0);
    check(e, -1.0);
    check(1.0, e);
    check(1.0, -e);
  }
  // Random arguments over 40 decades, both signs of x.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200000; ++i)
    check(std::abs(u(rng)) * std::pow(10.0, 20 * u(rng)), u(rng) * std::pow(10.0, 20 * u(rng)));
  INFO("worst " << worst_abs << " rad, " << worst_ulp << " ulp");
  CHECK(worst_abs <= 4.5e-16);
  CHECK(worst_ulp <= 2.0);
  // Arguments the reduction does not handle go to std::atan2: exact there.
  CHECK(detail::atan2_upper(0.0, 0.0) == 0.0);
  CHECK(detail::atan2_upper(0.0, -0.0) == std::atan2(0.0, -0.0));
  CHECK(detail::atan2_upper(0.0, -1.0) == std::atan2(0.0, -1.0));
  CHECK(detail::atan2_upper(1.0, 0.0) == std::atan2(1.0, 0.0));
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(detail::atan2_upper(inf, inf) == std::atan2(inf, inf));
  CHECK(detail::atan2_upper(inf, -3.0) == std::atan2(inf, -3.0));
  CHECK(std::isnan(detail::atan2_upper(std::nan(""), 1.0)));
  // float: evaluated in double and rounded, within 1 float ulp of std::atan2(float, float).
  float worst_f = 0;
  for (int i = 0; i <= n; ++i) {
    const float t = static_cast<float>(M_PI * i / n);
    const float y = std::sin(t), x = std::cos(t);
    const float fast = detail::atan2_upper(y, x), ref = std::atan2(y, x);
    const float u1 =
        std::nextafter(std::abs(ref), std::numeric_limits<float>::infinity()) - std::abs(ref);
    worst_f = std::max(worst_f, std::abs(fast - ref) / u1);
  }
  CHECK(worst_f <= 1.0f);
}

TEMPLATE_TEST_CASE("the per-step target terms give the kernels' values (q = 0.5 and general q)",
                   "[fields]", float, double) {
  using S = TestType;
  std::mt19937 rng(23);
  FieldScales<S> sc;
  const S tol = std::is_same_v<S, float> ? S(2e-5) : S(1e-12);  // relative
  for (S q : {S(0.2), S(0.5), S(0.9)}) {
    RepulsiveParams<S> p;
    p.d_min = S(0.2);
    p.d_max = S(2);
    p.q = q;
    for (int k = 0; k < 300; ++k) {
      const Vec3<S> x(uniform<S>(rng, -10, 10), uniform<S>(rng, -10, 10), uniform<S>(rng, 0, 10));
      const Vec3<S> target = x + uniform<S>(rng, 0.5, 60) * random_direction<S>(rng);
      const RepulsiveTargetTerms<S> t = repulsive_target_terms(x, target, p);
      const S r = (x - target).norm();
      CHECK(std::abs(t.r_q - std::pow(r, q)) <= tol * std::pow(r, q));
      const Vec3<S> pull = S(0.5) * q * std::pow(r, q - S(1)) * Vec3<S>((x - target) / r);
      CHECK((t.target_pull - pull).norm() <= tol * pull.norm());
      // One obstacle: a sphere of radius 1 about 0.3..1.9 away, static or moving.
      const Vec3<S> n = random_direction<S>(rng);
      const S d = uniform<S>(rng, 0.25, 1.95);
      ObstacleView<S> o;
      o.centre = x - (S(1) + d) * n;
      o.surface_point = x - d * n;
      o.normal = n;
      o.distance = d;
      o.speed = k % 2 ? S(0.7) : S(0);
      CHECK(std::abs(planning_angle(t, o.centre) - planning_angle(x, target, o.centre)) <=
            S(4) * std::numeric_limits<S>::epsilon());
      const Vec3<S> a = repulsive_force(x, target, o, p, sc).force;
      const Vec3<S> b = repulsive_force(t, o, n, p, sc).force;
      const Vec3<S> c = repulsive_force(t, o, p, sc).force;
      CHECK((a - b).norm() <= S(8) * tol * a.norm());
      CHECK((a - c).norm() <= S(8) * tol * a.norm());
      // Also the attractive overload that takes ||x - x_t||.
      AttractiveParams<S> ap;
      ap.switch_distance = S(4);
      CHECK(attractive_force(x, target, ap, sc).force ==
            attractive_force(Vec3<S>(x - target), r, ap, sc).force);
    }
  }
}

TEMPLATE_TEST_CASE("batched repulsive and inter-UAV kernels equal the per-term kernels", "[fields]",
                   float, double) {
  using S = TestType;
  std::mt19937 rng(29);
  FieldScales<S> sc;
  RepulsiveParams<S> p;
  p.d_min = S(0.2);
  p.d_max = S(2);
  InterUavParams<S> ip;
  ip.d_min = S(0.5);
  ip.d_max = S(10);
  ip.inner_region = InnerRegion::barrier;
  const S tol = std::is_same_v<S, float> ? S(1e-5) : S(1e-13);
  for (int round = 0; round < 50; ++round) {
    const Vec3<S> x(uniform<S>(rng, -10, 10), uniform<S>(rng, -10, 10), uniform<S>(rng, 0, 10));
    const Vec3<S> target = x + uniform<S>(rng, 0.5, 60) * random_direction<S>(rng);
    const RepulsiveTargetTerms<S> t = repulsive_target_terms(x, target, p);
    ObstacleBatch<S, 16> batch;
    ForceSum<S> expected;
    const std::size_t m = 1 + round % 16;
    for (std::size_t i = 0; i < m; ++i) {
      const Vec3<S> n = random_direction<S>(rng);
      const S d = uniform<S>(rng, -0.5, 2.5);  // beyond d_omax, inside d_omin, in between
      ObstacleView<S> o;
      o.centre = x - (S(1) + d) * n;
      o.normal = n;
      o.distance = d;
      o.speed = i % 4 == 3 ? S(0.5) : S(0);
      expected.add(repulsive_force(t, o, n, p, sc));
      batch.distance[i] = d;
      batch.normal[i] = n;
      batch.gradient[i] = n;
      batch.centre[i] = o.centre;
      batch.speed[i] = o.speed;
      batch.size = i + 1;
    }
    ForceSum<S> got;
    repulsive_forces(t, batch, p, sc, got);
    CHECK(got.any_barrier == expected.any_barrier);
    CHECK((got.finite - expected.finite).norm() <= tol * (S(1) + expected.finite.norm()));
    CHECK((got.barrier - expected.barrier).norm() <= tol * (S(1) + expected.barrier.norm()));

    PairBatch<S, 16> pairs;
    ForceSum<S> expected_uav;
    for (InterUavAttraction mode : {InterUavAttraction::literal, InterUavAttraction::deviation}) {
      ip.attraction = mode;
      pairs.size = 0;
      expected_uav = ForceSum<S>();
      for (std::size_t i = 0; i < m; ++i) {
        const Vec3<S> xj = x + uniform<S>(rng, 0.1, 12) * random_direction<S>(rng);
        const S w = uniform<S>(rng, 0.5, 3), de = uniform<S>(rng, 1, 6);
        expected_uav.add(inter_uav_force(x, xj, w, de, ip, sc));
        pairs.diff[i] = x - xj;
        pairs.weight[i] = w;
        pairs.expected_distance[i] = de;
        pairs.size = i + 1;
      }
      ForceSum<S> got_uav;
      inter_uav_forces(pairs, ip, sc, got_uav);
      CHECK(got_uav.any_barrier == expected_uav.any_barrier);
      CHECK((got_uav.finite - expected_uav.finite).norm() <=
            tol * (S(1) + expected_uav.finite.norm()));
      CHECK((got_uav.barrier - expected_uav.barrier).norm() <=
            tol * (S(1) + expected_uav.barrier.norm()));
    }
  }
}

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
