// The potentials themselves, pinned to numbers worked out by hand: Eq. 12 with the gains of
// Eq. 14-15, Eq. 16 with the gain of Eq. 18-19 and the planning angle of Eq. 20, Eq. 21 with the
// gains of Eq. 23-24, and the classic APF's Eq. 6 and Eq. 8, at points in every branch.
//
// test_fields.cpp checks every force against the gradient of its potential; that cannot see a
// scale shared by a potential and its force (Eq. 16 and 17 both times 2 pass it). Here each value
// is compared with a number computed from the paper's formula by hand: each comment gives the
// inputs, every intermediate and the result (exponentials and pi to 20 digits; the products were
// checked with 30-digit arithmetic). The inputs are chosen so the arithmetic stays simple: squared
// norms of (3, 4, 12), rho values 0.25 ... 8, square roots of perfect squares.
//
// Tolerance: every value below is at most ~10 correctly rounded double operations plus one
// std::exp (glibc: < 1 ulp), one std::pow/sqrt and one atan2 (planning_angle: within 2 ulp of
// std::atan2). The relative error is therefore below ~20 eps = 4.4e-15; kRel = 1e-13 (~450 eps)
// leaves a wide margin and is still 10 orders of magnitude below the smallest change a wrong
// formula makes at these points (the smallest: beta = 1 + pi e^-8 = 1.00105 vs 1, i.e. 1e-3).
#include <catch2/catch.hpp>
#include <cmath>
#include <iomanip>
#include <limits>

#include "iapf/fields/attractive.hpp"
#include "iapf/fields/classic_apf.hpp"
#include "iapf/fields/inter_uav.hpp"
#include "iapf/fields/repulsive.hpp"

using namespace iapf;

namespace {

constexpr double kRel = 1e-13;

/// |got - want| <= kRel |want|, with both numbers in the message.
void check_value(double got, double want) {
  INFO("got " << std::setprecision(17) << got << ", hand-worked " << want << ", relative error "
              << std::abs(got - want) / std::abs(want));
  CHECK(std::abs(got - want) <= kRel * std::abs(want));
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

// ---------------------------------------------------------------------------------------------
// Eq. 12: U = 0.5 alpha ||x - x_t||^2, alpha = 1 + e^(-1/rho) inside d_uij, 1 + e^(1/rho) outside
// (Eq. 14), rho = | ||x - x_t|| - d_uij | (Eq. 15). Throughout x - x_t = (3, 4, 12):
// ||x - x_t||^2 = 9 + 16 + 144 = 169, ||x - x_t|| = 13, so U = 84.5 alpha.
TEST_CASE("attractive potential (Eq. 12) with the gains of Eq. 14-15 at hand-worked points",
          "[fields][potential]") {
  const Vec3<double> target(1, -2, 5);
  const Vec3<double> x = target + Vec3<double>(3, 4, 12);
  const double cap = FieldScales<double>().exponent_cap;  // 30
  AttractiveParams<double> p;
  const auto U = [&] {
    return attractive_potential(x, target, attractive_gain((x - target).norm(), p, cap));
  };

  SECTION("outside d_uij, rho = 1") {
    // d_uij = 12: 13 > 12, rho = |13 - 12| = 1, alpha = 1 + e^(1/1) = 1 + 2.7182818284590452354
    // = 3.7182818284590452354; U = 0.5 * 3.7182818284590452354 * 169 = 314.19481450478932239.
    p.switch_distance = 12;
    check_value(attractive_rho(13.0, p), 1.0);
    check_value(attractive_gain(13.0, p, cap), 3.7182818284590452354);
    check_value(U(), 314.19481450478932239);
  }
  SECTION("outside d_uij, rho = 0.25") {
    // d_uij = 12.75: rho = 0.25, 1/rho = 4, alpha = 1 + e^4 = 1 + 54.598150033144239078
    // = 55.598150033144239078; U = 84.5 * 55.598150033144239078 = 4698.0436778006882021.
    p.switch_distance = 12.75;
    check_value(U(), 4698.0436778006882021);
  }
  SECTION("inside d_uij, rho = 1") {
    // d_uij = 14: 13 < 14, rho = 1, alpha = 1 + e^(-1) = 1 + 0.36787944117144233 =
    // 1.3678794411714423216; U = 84.5 * 1.3678794411714423216 = 115.58581277898687617.
    p.switch_distance = 14;
    check_value(attractive_gain(13.0, p, cap), 1.3678794411714423216);
    check_value(U(), 115.58581277898687617);
  }
  SECTION("inside d_uij, rho = 0.5") {
    // d_uij = 13.5: rho = 0.5, 1/rho = 2, alpha = 1 + e^(-2) = 1 + 0.13533528323661269189 =
    // 1.1353352832366126919; U = 84.5 * 1.1353352832366126919 = 95.935831433493772465.
    p.switch_distance = 13.5;
    check_value(U(), 95.935831433493772465);
  }
  SECTION("at d_uij, rho = 0: the exponent is capped") {
    // d_uij = 13: rho = 0 <= 1/cap, so 1/rho is replaced by the cap 30 and, not being inside
    // (13 < 13 is false), the sign is +: alpha = 1 + e^30 = 1 + 10686474581524.462147 =
    // 10686474581525.462147; U = 84.5 * 10686474581525.462147 = 903007102138901.55142.
    p.switch_distance = 13;
    check_value(U(), 903007102138901.55142);
  }
  SECTION("at the target the potential is 0 whatever the gain") {
    CHECK(attractive_potential(target, target, 3.7) == 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Eq. 16: U = 0.5 beta (1/d - 1/d_omax)^2 ||x - x_t||^q inside (d_omin, d_omax], +infinity in
// [0, d_omin], 0 beyond d_omax. Eq. 18: beta = 1 + theta e^(v_o - rho) for a moving obstacle
// (theta > 0, v_o > 0, in the region), 1 + theta e^(-rho) otherwise; Eq. 19: rho = d - d_omin;
// Eq. 20: theta = the angle at the UAV between the target and the obstacle centre.
// d_omin = 2, d_omax = 20, q = 0.5 (the paper's values); the UAV at the origin.
TEST_CASE("repulsive potential (Eq. 16) with the gain of Eq. 18-20 at hand-worked points",
          "[fields][potential]") {
  RepulsiveParams<double> p;
  p.d_min = 2;
  p.d_max = 20;
  p.q = 0.5;
  const double cap = FieldScales<double>().exponent_cap;  // 30
  const Vec3<double> x = Vec3<double>::Zero();
  // U at surface distance d of an obstacle centred at `centre`, moving at v_o, target `target`:
  // the whole chain theta (Eq. 20) -> beta (Eq. 18-19) -> U (Eq. 16).
  const auto U = [&](double d, const Vec3<double>& target, const Vec3<double>& centre,
                     double v_o) {
    const double theta = planning_angle(x, target, centre);
    const double beta = repulsive_gain(theta, v_o, d, p, cap);
    return repulsive_potential(d, (x - target).norm(), beta, p);
  };
  // Target 16 m ahead: r = 16, r^q = sqrt(16) = 4. A sphere of radius 2 with its centre 6 m from
  // the UAV: d = 6 - 2 = 4, rho = 4 - 2 = 2, k = 1/4 - 1/20 = 0.2, k^2 = 0.04, so
  // U = 0.5 * beta * 0.04 * 4 = 0.08 beta.
  const Vec3<double> target(16, 0, 0);

  SECTION("static obstacle, theta = pi/2") {
    // Centre (0, 6, 0): theta = pi/2 = 1.5707963267948966192; beta = 1 + theta e^(-rho) =
    // 1 + 1.5707963267948966192 * 0.13533528323661269189 = 1.2125841657938181642;
    // U = 0.08 * 1.2125841657938181642 = 0.097006733263505453138.
    check_value(repulsive_gain(1.5707963267948966, 0.0, 4.0, p, cap), 1.2125841657938181642);
    check_value(U(4, target, {0, 6, 0}, 0.0), 0.097006733263505453138);
  }
  SECTION("moving obstacle (v_o = 3), theta = pi/2") {
    // v_o - rho = 3 - 2 = 1: beta = 1 + (pi/2) e^1 = 1 + 1.5707963267948966192 *
    // 2.7182818284590452354 = 5.2698671113367835327; U = 0.08 * 5.2698671113367835327 =
    // 0.42158936890694268262.
    check_value(U(4, target, {0, 6, 0}, 3.0), 0.42158936890694268262);
  }
  SECTION("moving obstacle (v_o = 1), theta = pi/4") {
    // Centre (3 sqrt 2, 3 sqrt 2, 0), 6 m away at 45 degrees: theta = pi/4 =
    // 0.78539816339744830962; v_o - rho = 1 - 2 = -1: beta = 1 + 0.78539816339744830962 *
    // 0.36787944117144232160 = 1.2889318374477304295; U = 0.08 * 1.2889318374477304295 =
    // 0.10311454699581843436.
    const double c = 3 * std::sqrt(2.0);
    check_value(U(4, target, {c, c, 0}, 1.0), 0.10311454699581843436);
  }
  SECTION("moving obstacle without the obstacle speed (A3): the static gain") {
    // use_obstacle_speed = false: beta = 1 + (pi/2) e^(-2) as for a static obstacle, U =
    // 0.097006733263505453138 (not the 0.42158936890694268262 of v_o = 3 with the speed).
    p.use_obstacle_speed = false;
    check_value(U(4, target, {0, 6, 0}, 3.0), 0.097006733263505453138);
  }
  SECTION("obstacle on the line to the target, theta = 0") {
    // Centre (6, 0, 0), between the UAV and its target: theta = 0, beta = 1 + 0 = 1 even when it
    // moves; U = 0.08 * 1 = 0.08.
    check_value(U(4, target, {6, 0, 0}, 3.0), 0.08);
    check_value(U(4, target, {6, 0, 0}, 0.0), 0.08);
  }
  SECTION("behind the UAV, theta = pi, farther out: d = 10, r = 25") {
    // Target (25, 0, 0): r^q = 5. Centre (-12, 0, 0), radius 2: d = 10, rho = 8, k = 1/10 -
    // 1/20 = 0.05, k^2 = 0.0025; theta = pi = 3.1415926535897932385; beta = 1 + pi e^(-8) =
    // 1 + 3.1415926535897932385 * 0.00033546262790251183882 = 1.0010538869273724576;
    // U = 0.5 * 1.0010538869273724576 * 0.0025 * 5 = 0.00625 * 1.0010538869273724576 =
    // 0.0062565867932960778599.
    check_value(U(10, {25, 0, 0}, {-12, 0, 0}, 0.0), 0.0062565867932960778599);
  }
  SECTION("q = 0.25") {
    // r^q = 16^0.25 = 2: U = 0.5 * beta * 0.04 * 2 = 0.04 beta, beta = 1.2125841657938181642
    // (static, theta = pi/2): U = 0.048503366631752726569.
    p.q = 0.25;
    check_value(U(4, target, {0, 6, 0}, 0.0), 0.048503366631752726569);
  }
  SECTION("the exponent of Eq. 18 is capped") {
    // v_o = 40: v_o - rho = 38 > 30, so e^30 = 10686474581524.462147; beta = 1 + (pi/2) *
    // 10686474581524.462147 = 16786275019046.655136; U = 0.08 beta = 1342902001523.7324109.
    check_value(U(4, target, {0, 6, 0}, 40.0), 1342902001523.7324109);
  }
  SECTION("the boundaries: 0 at and beyond d_omax, +infinity at and inside d_omin") {
    // d = d_omax: k = 1/20 - 1/20 = 0. Beyond it the field is 0 (beta does not matter).
    CHECK(repulsive_potential(20.0, 16.0, 5.0, p) == 0.0);
    CHECK(repulsive_potential(20.5, 16.0, 5.0, p) == 0.0);
    CHECK(repulsive_potential(2.0, 16.0, 1.0, p) == kInf);
    CHECK(repulsive_potential(1.0, 16.0, 1.0, p) == kInf);
    CHECK(repulsive_potential(-1.0, 16.0, 1.0, p) == kInf);
    // Just inside d_omin's edge the potential is finite: d = 2.5, k = 0.4 - 0.05 = 0.35,
    // k^2 = 0.1225; beta = 2, r^q = 4: U = 0.5 * 2 * 0.1225 * 4 = 0.49.
    check_value(repulsive_potential(2.5, 16.0, 2.0, p), 0.49);
  }
}

// ---------------------------------------------------------------------------------------------
// Eq. 21, one pair: 0.5 a alpha ||x_i - x_j||^2 for d in (d_uij, d_umax] (literal; the deviation
// form uses (d - d_uij)^2), 0.5 a beta (1/d - 1/d_uij)^2 for d in [d_umin, d_uij), 0 at d_uij
// and beyond d_umax; below d_umin 0 as printed, or +infinity (barrier). Eq. 23: alpha = 1 + e^rho,
// beta = 1 + e^(-rho); Eq. 24: rho = |d - d_uij|. d_umin = 2, d_umax = 100, d_uij = 10.
TEST_CASE("inter-UAV potential (Eq. 21) with the gains of Eq. 23-24 at hand-worked points",
          "[fields][potential]") {
  InterUavParams<double> p;
  p.d_min = 2;
  p.d_max = 100;
  const double cap = FieldScales<double>().exponent_cap;  // 30
  const double dij = 10;
  // The branch's gain as the kernels and V(t) pick it: alpha above d_uij, beta below.
  const auto U = [&](double d, double a) {
    const double rho = inter_uav_rho(d, dij);
    const double gain = d > dij ? inter_uav_attraction_gain(rho, cap)
                                : inter_uav_repulsion_gain(rho, cap);
    return inter_uav_potential(d, a, dij, gain, p);
  };

  SECTION("attraction, d = 11, a = 2") {
    // rho = 1, alpha = 1 + e = 3.7182818284590452354. Literal: U = 0.5 * 2 * 3.71828... * 11^2
    // = 121 * 3.7182818284590452354 = 449.91210124354447348. Deviation: (d - d_uij)^2 = 1,
    // U = 0.5 * 2 * 3.7182818284590452354 * 1 = 3.7182818284590452354.
    check_value(inter_uav_attraction_gain(1.0, cap), 3.7182818284590452354);
    check_value(U(11, 2), 449.91210124354447348);
    p.attraction = InterUavAttraction::deviation;
    check_value(U(11, 2), 3.7182818284590452354);
  }
  SECTION("attraction with the exponent capped, d = 50, a = 1") {
    // rho = 40 > 30: alpha = 1 + e^30 = 10686474581525.462147. Literal: U = 0.5 * 2500 * alpha
    // = 13358093226906827.684; deviation: 0.5 * 40^2 * alpha = 800 alpha = 8549179665220369.7176.
    check_value(U(50, 1), 13358093226906827.684);
    p.attraction = InterUavAttraction::deviation;
    check_value(U(50, 1), 8549179665220369.7176);
  }
  SECTION("repulsion, d = 5, a = 2") {
    // rho = 5, beta = 1 + e^(-5) = 1 + 0.0067379469990854671 = 1.0067379469990854671;
    // k = 1/5 - 1/10 = 0.1, k^2 = 0.01; U = 0.5 * 2 * 1.0067379469990854671 * 0.01 =
    // 0.010067379469990854671 (the same in both attraction forms).
    check_value(inter_uav_repulsion_gain(5.0, cap), 1.0067379469990854671);
    check_value(U(5, 2), 0.010067379469990854671);
    p.attraction = InterUavAttraction::deviation;
    check_value(U(5, 2), 0.010067379469990854671);
  }
  SECTION("repulsion, d = 8, a = 1") {
    // rho = 2, beta = 1 + e^(-2) = 1.1353352832366126919; k = 1/8 - 1/10 = 0.025,
    // k^2 = 0.000625; U = 0.5 * 1 * 1.1353352832366126919 * 0.000625 = 0.00035479227601144146622.
    check_value(U(8, 1), 0.00035479227601144146622);
  }
  SECTION("the boundaries") {
    CHECK(U(10, 2) == 0.0);   // d = d_uij: neither branch
    CHECK(U(101, 2) == 0.0);  // beyond d_umax (the literal branch would give 0.5 * 2 * ... > 0)
    // d = d_umax is still inside: rho = 90 capped at 30, U = 0.5 * 1 * (1 + e^30) * 100^2 =
    // 5000 * 10686474581525.462147 = 53432372907627310.735.
    check_value(U(100, 1), 53432372907627310.735);
    // d = d_umin is inside too: rho = 8, beta = 1 + e^(-8) = 1.00033546262790251184;
    // k = 1/2 - 1/10 = 0.4, k^2 = 0.16; U = 0.5 * 1 * 1.00033546262790251184 * 0.16 =
    // 0.080026837010232200947.
    check_value(U(2, 1), 0.080026837010232200947);
    // Below d_umin: 0 as printed, +infinity as a barrier.
    CHECK(U(1.5, 1) == 0.0);
    p.inner_region = InnerRegion::barrier;
    CHECK(U(1.5, 1) == kInf);
  }
}

// ---------------------------------------------------------------------------------------------
// The classic APF (A1): Eq. 6, U_ut = 0.5 alpha_ut ||x - x_t||^2; Eq. 8, U_uo = 0.5 beta_uo
// (1/d - 1/d_o)^2 for 0 < d <= d_o, 0 beyond, +infinity for d <= 0. Non-unit gains, so that a
// dropped gain shows: alpha_ut = 2, beta_uo = 3, d_o = 20.
TEST_CASE("classic APF potentials (Eq. 6, 8) at hand-worked points", "[fields][potential]") {
  ClassicApfParams<double> p;
  p.attractive_gain = 2;
  p.repulsive_gain = 3;
  p.influence_distance = 20;
  SECTION("Eq. 6") {
    // x - x_t = (3, 4, 12): ||.||^2 = 169, U = 0.5 * 2 * 169 = 169.
    const Vec3<double> t(-1, 2, 3);
    check_value(classic_attractive_potential(Vec3<double>(t + Vec3<double>(3, 4, 12)), t, p),
                169.0);
    // alpha_ut = 0.5: U = 0.5 * 0.5 * 169 = 42.25.
    p.attractive_gain = 0.5;
    check_value(classic_attractive_potential(Vec3<double>(t + Vec3<double>(3, 4, 12)), t, p),
                42.25);
    CHECK(classic_attractive_potential(t, t, p) == 0.0);
  }
  SECTION("Eq. 8 inside d_o") {
    // d = 4: k = 1/4 - 1/20 = 0.2, k^2 = 0.04, U = 0.5 * 3 * 0.04 = 0.06.
    check_value(classic_repulsive_potential(4.0, p), 0.06);
    // d = 10: k = 0.1 - 0.05 = 0.05, k^2 = 0.0025, U = 0.5 * 3 * 0.0025 = 0.00375.
    check_value(classic_repulsive_potential(10.0, p), 0.00375);
    // d = 0.5: k = 2 - 0.05 = 1.95, k^2 = 3.8025, U = 0.5 * 3 * 3.8025 = 5.70375.
    check_value(classic_repulsive_potential(0.5, p), 5.70375);
  }
  SECTION("Eq. 8 at and beyond d_o, and inside the obstacle") {
    CHECK(classic_repulsive_potential(20.0, p) == 0.0);  // k = 0
    CHECK(classic_repulsive_potential(21.0, p) == 0.0);
    CHECK(classic_repulsive_potential(0.0, p) == kInf);
    CHECK(classic_repulsive_potential(-1.0, p) == kInf);
  }
}
