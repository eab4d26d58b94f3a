// Tests include/iapf/fields/repulsive.hpp.
// The repulsive field, Eq. 16-20: Eq. 17 is minus the gradient of Eq. 16, the gain of Eq. 18,
// the planning angle of Eq. 20 and its atan2; and the fast paths of the control step, the
// per-step target terms and the batched kernels (the batch test covers inter_uav_forces of
// fields/inter_uav.hpp too).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "iapf/fields/attractive.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"
#include "support/field_checks.hpp"

using namespace iapf;
using namespace iapf_test;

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

// --- Fast paths of the control step (issue 4): each must agree with the plain kernel. ---

namespace {

// The arguments the atan2 tests sweep, (y >= 0, x): the half circle at two radii, angles from
// 1e-300 rad up to 1 rad away from 0, pi/2 and pi, tiny ratios, random arguments over 40 decades.
template <class S>
std::vector<std::pair<S, S>> atan2_arguments() {
  std::vector<std::pair<S, S>> out;
  const auto add = [&](double y, double x) {
    out.emplace_back(static_cast<S>(y), static_cast<S>(x));
  };
  const int n = 400000;
  for (int i = 0; i <= n; ++i) {
    const double t = M_PI * i / n;
    add(std::sin(t), std::cos(t));
    add(3e5 * std::sin(t), 3e5 * std::cos(t));
  }
  const double smallest = std::is_same_v<S, float> ? 1e-37 : 1e-300;
  for (double e = smallest; e < 1; e *= 1.05) {
    for (double c : {0.0, M_PI / 2, M_PI})
      for (double s : {-1.0, 1.0}) {
        const double t = c + s * e;
        if (t >= 0 && t <= M_PI) add(std::sin(t), std::cos(t));
      }
    add(e, 1.0);
    add(e, -1.0);
    add(1.0, e);
    add(1.0, -e);
  }
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const double decades = std::is_same_v<S, float> ? 15 : 20;
  for (int i = 0; i < 200000; ++i)
    add(std::abs(u(rng)) * std::pow(10.0, decades * u(rng)),
        u(rng) * std::pow(10.0, decades * u(rng)));
  return out;
}

// detail::atan2_upper on SIMD lanes, each lane its own argument (the last group padded).
template <class S>
std::vector<S> lane_atan2(const std::vector<std::pair<S, S>>& args) {
  using L = detail::Lanes<S>;
  std::vector<S> out(args.size());
  for (std::size_t g = 0; g < args.size(); g += L::size) {
    S y[L::size], x[L::size], r[L::size];
    for (std::size_t i = 0; i < L::size; ++i) {
      const std::size_t k = std::min(g + i, args.size() - 1);
      y[i] = args[k].first;
      x[i] = args[k].second;
    }
    detail::atan2_upper(L::load(y), L::load(x)).store(r);
    for (std::size_t i = 0; i < L::size && g + i < args.size(); ++i) out[g + i] = r[i];
  }
  return out;
}

// The largest distance from std::atan2 over the arguments: radians and units in the last place.
template <class S>
std::pair<S, S> worst_atan2_error(const std::vector<std::pair<S, S>>& args,
                                  const std::vector<S>& got) {
  S worst_abs = 0, worst_ulp = 0;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const S ref = std::atan2(args[k].first, args[k].second);
    const S u = std::nextafter(std::abs(ref), std::numeric_limits<S>::infinity()) - std::abs(ref);
    worst_abs = std::max(worst_abs, std::abs(got[k] - ref));
    const S ulps = ref == 0 ? (got[k] == 0 ? S(0) : S(1e30)) : std::abs(got[k] - ref) / u;
    worst_ulp = std::max(worst_ulp, ulps);
  }
  return {worst_abs, worst_ulp};
}

}  // namespace

TEST_CASE("atan2_upper is within 2 ulp (4.5e-16 rad) of std::atan2 on [0, pi]", "[fields]") {
  const std::vector<std::pair<double, double>> args = atan2_arguments<double>();
  std::vector<double> got(args.size());
  for (std::size_t k = 0; k < args.size(); ++k)
    got[k] = detail::atan2_upper(args[k].first, args[k].second);
  const auto [worst_abs, worst_ulp] = worst_atan2_error(args, got);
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
  const std::vector<std::pair<float, float>> fargs = atan2_arguments<float>();
  std::vector<float> fgot(fargs.size());
  for (std::size_t k = 0; k < fargs.size(); ++k)
    fgot[k] = detail::atan2_upper(fargs[k].first, fargs[k].second);
  CHECK(worst_atan2_error(fargs, fgot).second <= 1.0f);
}

TEST_CASE("atan2_upper on SIMD lanes keeps the scalar bounds (float: 3 ulp, evaluated in float)",
          "[fields]") {
  if constexpr (detail::lanes_available<double>) {
    const std::vector<std::pair<double, double>> args = atan2_arguments<double>();
    const auto [worst_abs, worst_ulp] = worst_atan2_error(args, lane_atan2(args));
    INFO("double lanes: worst " << worst_abs << " rad, " << worst_ulp << " ulp");
    CHECK(worst_abs <= 4.5e-16);
    CHECK(worst_ulp <= 2.0);
    // The lanes outside the reduction's domain take std::atan2, whatever their neighbours hold.
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<double, double>> special = {
        {0.0, 0.0}, {0.0, -0.0}, {inf, inf}, {inf, -3.0}, {1.0, 0.5}, {0.0, -1.0}, {2.0, -7.0}};
    const std::vector<double> r = lane_atan2(special);
    for (std::size_t k = 0; k < special.size(); ++k)
      CHECK(r[k] == std::atan2(special[k].first, special[k].second));
    CHECK(std::isnan(lane_atan2(std::vector<std::pair<double, double>>{{std::nan(""), 1.0}})[0]));
  }
  if constexpr (detail::lanes_available<float>) {
    // In float the rational's 10 operations round in float: a few ulp instead of the scalar
    // function's 1 (it evaluates in double). 3 ulp is 3.6e-7 relative, far below what the
    // planning angle's use needs (beta = 1 + theta e^...).
    const std::vector<std::pair<float, float>> args = atan2_arguments<float>();
    const auto [worst_abs, worst_ulp] = worst_atan2_error(args, lane_atan2(args));
    INFO("float lanes: worst " << worst_abs << " rad, " << worst_ulp << " ulp");
    CHECK(worst_ulp <= 3.0f);
  }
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
      batch.push(d, n, n, o.centre, o.speed);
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
        pairs.push(x - xj, w, de);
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

namespace {

// A lane kernel's sum against its scalar loop's: the same barriers (unit pushes, added in the
// same order), finite forces within `tolerance`.
template <class S>
void check_lanes_match_scalar(const ForceSum<S>& lanes, const ForceSum<S>& scalar, S tolerance) {
  CHECK(lanes.any_barrier == scalar.any_barrier);
  CHECK(lanes.finite.allFinite());
  CHECK((lanes.finite - scalar.finite).norm() <= tolerance);
  CHECK(lanes.barrier == scalar.barrier);
}

}  // namespace

TEMPLATE_TEST_CASE("the SIMD lane kernel of Eq. 17-20 equals the obstacle-by-obstacle kernel, "
                   "rare lanes included",
                   "[fields]", float, double) {
  using S = TestType;
  if constexpr (detail::lanes_available<S>) {
    std::mt19937 rng(31);
    RepulsiveParams<S> p;
    p.d_min = S(0.2);
    p.d_max = S(2);
    // Relative to the largest term: the sum runs in another order (partial sums per lane), the
    // compiler may contract multiply-adds differently, and float lanes evaluate the planning
    // angle in float (3 ulp): a few ulp of the terms' size per term.
    const S tol = S(64) * std::numeric_limits<S>::epsilon();
    const S nan = std::numeric_limits<S>::quiet_NaN();
    int barriers = 0, capped = 0, degenerate = 0, at_target = 0;
    for (int round = 0; round < 400; ++round) {
      FieldScales<S> sc;
      // Every fourth round a force cap that some terms exceed: those lanes go through saturate().
      if (round % 4 == 1) sc.force_limit = S(0.05);
      const Vec3<S> x(uniform<S>(rng, -10, 10), uniform<S>(rng, -10, 10), uniform<S>(rng, 0, 10));
      const bool on_target = round % 13 == 5;  // theta = 0 for every obstacle (Eq. 20 degenerate)
      const Vec3<S> target = on_target ? x : Vec3<S>(x + uniform<S>(rng, 0.5, 60) *
                                                           random_direction<S>(rng));
      at_target += on_target;
      const RepulsiveTargetTerms<S> t = repulsive_target_terms(x, target, p);
      ObstacleBatch<S, 16> batch;
      const std::size_t m = 1 + round % 16;  // every partial last group
      S largest = S(0);
      for (std::size_t i = 0; i < m; ++i) {
        const Vec3<S> n = random_direction<S>(rng);
        S d = uniform<S>(rng, -0.5, 2.5);  // beyond d_omax, inside d_omin, in between
        if (i == 7 && round % 5 == 0) d = nan;  // a NaN distance contributes nothing
        Vec3<S> centre = x - (S(1) + d) * n;
        if (i == 2 && round % 7 == 3) {  // centre at the UAV: theta = 0
          centre = x;
          ++degenerate;
        }
        batch.push(d, n, n, centre, i % 3 == 1 ? uniform<S>(rng, 0, 4) : S(0));
        barriers += d <= p.d_min;
      }
      ForceSum<S> scalar, lanes;
      detail::repulsive_forces_scalar(t, batch, p, sc, scalar);
      detail::repulsive_forces_lanes(t, batch, p, sc, lanes);
      for (std::size_t i = 0; i < m; ++i) {
        ForceSum<S> one;
        ObstacleBatch<S, 16> single;
        single.push(batch.distance[i], batch.normal_at(i), batch.gradient_at(i),
                    batch.centre_at(i), batch.speed[i]);
        detail::repulsive_forces_scalar(t, single, p, sc, one);
        largest = std::max(largest, one.finite.norm());
        capped += one.finite.norm() >= sc.force_limit * S(0.999);
      }
      check_lanes_match_scalar(lanes, scalar, tol * m * largest);
    }
    // The rare lanes were exercised.
    CHECK(barriers > 100);
    CHECK(capped > 50);
    CHECK(degenerate > 20);
    CHECK(at_target > 20);
  }
}

TEMPLATE_TEST_CASE("the SIMD lane kernel of Eq. 21-24 equals the pair-by-pair kernel, rare lanes "
                   "included",
                   "[fields]", float, double) {
  using S = TestType;
  if constexpr (detail::lanes_available<S>) {
    std::mt19937 rng(37);
    // As for the obstacles: a few ulp of the largest term per term (another sum order).
    const S tol = S(64) * std::numeric_limits<S>::epsilon();
    int barriers = 0, capped = 0, coincident = 0;
    for (InterUavAttraction mode : {InterUavAttraction::literal, InterUavAttraction::deviation}) {
      for (InnerRegion inner : {InnerRegion::zero, InnerRegion::barrier}) {
        InterUavParams<S> p;
        p.d_min = S(0.5);
        p.d_max = S(10);
        p.attraction = mode;
        p.inner_region = inner;
        for (int round = 0; round < 200; ++round) {
          FieldScales<S> sc;
          if (round % 4 == 1) sc.force_limit = S(0.5);  // some terms above the cap
          PairBatch<S, 16> pairs;
          const std::size_t m = 1 + round % 16;  // every partial last group
          S largest = S(0);
          for (std::size_t i = 0; i < m; ++i) {
            // From coincident (no direction) through d_umin, d_uij and d_umax to beyond it.
            S r = uniform<S>(rng, 0, 12);
            if (i == 3 && round % 6 == 0) {
              r = S(0);
              ++coincident;
            }
            const S de = uniform<S>(rng, 1, 6);
            const S w = uniform<S>(rng, 0.5, 3);
            // d = d_uij exactly for some pairs (along an axis, so that every order of evaluating
            // the norm gives d_uij): the literal law jumps there (-2 a (x_i - x_j) above, 0 at and
            // below), so d must not differ by an ulp between the kernels.
            const bool at_expected = i == 5 && round % 5 == 0;
            const Vec3<S> diff =
                at_expected ? Vec3<S>(de, S(0), S(0)) : Vec3<S>(r * random_direction<S>(rng));
            pairs.push(diff, w, de);
            barriers += inner == InnerRegion::barrier && r < p.d_min;
            ForceSum<S> one;
            PairBatch<S, 16> single;
            single.push(pairs.diff_at(i), w, de);
            detail::inter_uav_forces_scalar(single, p, sc, one);
            largest = std::max(largest, one.finite.norm());
            capped += one.finite.norm() >= sc.force_limit * S(0.999);
          }
          ForceSum<S> scalar, lanes;
          detail::inter_uav_forces_scalar(pairs, p, sc, scalar);
          detail::inter_uav_forces_lanes(pairs, p, sc, lanes);
          check_lanes_match_scalar(lanes, scalar, tol * m * largest);
        }
      }
    }
    CHECK(barriers > 50);
    CHECK(capped > 50);
    CHECK(coincident > 20);
  }
}
