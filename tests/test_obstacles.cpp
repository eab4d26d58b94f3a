// Tests of include/iapf/obstacles.hpp: the closed-form surface queries against independent
// references (tests/support/obstacle_reference.hpp: written from the definitions, evaluated in long
// double), the moving-obstacle track and validation. FCL's query: tests/fcl/test_distance.cpp. Seeded random points in every Voronoi region.
//
// Tolerances. The library works in S. Each result coordinate is a short chain of roundings
// (local coordinates p - position, a sum of squares, sqrt, one division, a product with a unit
// vector, adding the position back), each rounding at most eps * scale, where scale is the largest
// magnitude involved (coordinates of p and the obstacle, radius, height). So every quantity is
// within a small multiple of eps * scale of the exact value for the given inputs; the reference is
// exact to long double precision for those inputs. tol = 16 eps scale bounds that chain (the
// largest error measured over all the points below is 2.6 eps scale, for FCL vs the closed form).
// FCL runs the same kind of chain plus a frame change and back (two more roundings).
// Where a quantity is ill-conditioned the bound is scaled by the condition number, derived at the
// check (normals from (p - point) / d, the centre-line point's lever arm).

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "iapf/obstacles.hpp"

#include "support/obstacle_reference.hpp"

using namespace iapf_test;  // NOLINT: the reference geometry is this file's vocabulary

// =============================================================================================
// Validation

TEMPLATE_TEST_CASE("validate accepts well-formed obstacles, including the paper's Table 1",
                   "[obstacles][validate]", float, double) {
  using S = TestType;
  const struct {
    ObstacleShape shape;
    double x, y, z;
  } table1[] = {{ObstacleShape::cylinder, 50, 382, 0},   {ObstacleShape::cylinder, 118, 450, 0},
                {ObstacleShape::hemisphere, 350, 50, 0}, {ObstacleShape::hemisphere, 450, 150, 0},
                {ObstacleShape::sphere, 135, 365, 95},   {ObstacleShape::sphere, 220, 280, 115},
                {ObstacleShape::sphere, 220, 280, 75},   {ObstacleShape::sphere, 15, 150, 52}};
  for (const auto& row : table1) {
    Obstacle<S> o;
    o.shape = row.shape;
    o.position = Vec3<S>(S(row.x), S(row.y), S(row.z));
    o.radius = S(20);
    o.height = S(150);
    CHECK(iapf::validate(o) .empty());
  }
  CHECK(iapf::validate(Obstacle<S>{}) .empty());  // the defaults are valid

  ObstacleTrack<S> moving;  // the paper's moving sphere
  moving.body.position = Vec3<S>(120, 25, 95);
  moving.body.radius = S(10);
  moving.moving = true;
  moving.end = Vec3<S>(25, 120, 95);
  moving.speed = S(5);
  CHECK(iapf::validate(moving) .empty());
  CHECK(iapf::validate(ObstacleTrack<S>{}) .empty());  // static, speed 0 is fine
}

TEMPLATE_TEST_CASE("validate rejects non-positive or non-finite radius, height, position, velocity",
                   "[obstacles][validate]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  // Exactly one issue, and its key path is the field's.
  auto names = [](const iapf::ConfigIssues& issues, const std::string& field) {
    return issues.size() == 1 && issues[0].path == "obstacle." + field;
  };
  for (ObstacleShape shape : kShapes) {
    for (S bad : {S(0), S(-1), -S(0), nan, inf, -inf}) {
      Obstacle<S> o;
      o.shape = shape;
      o.radius = bad;
      INFO("radius " << bad);
      CHECK(names(iapf::validate(o), "radius"));
    }
    Obstacle<S> o;
    o.shape = shape;
    o.position.y() = nan;
    CHECK(names(iapf::validate(o), "position"));
    o.position.y() = S(0);
    o.velocity.z() = inf;
    CHECK(names(iapf::validate(o), "velocity"));
  }
  for (S bad : {S(0), S(-2), nan, inf}) {
    Obstacle<S> o;
    o.shape = ObstacleShape::cylinder;
    o.height = bad;
    CHECK(names(iapf::validate(o), "height"));
    o.shape = ObstacleShape::sphere;  // height is a cylinder-only field
    CHECK(iapf::validate(o) .empty());
    o.shape = ObstacleShape::hemisphere;
    CHECK(iapf::validate(o) .empty());
  }
  Obstacle<S> o;
  o.shape = static_cast<ObstacleShape>(7);
  CHECK(names(iapf::validate(o), "shape"));
}

TEMPLATE_TEST_CASE("validate of a track rejects non-positive or NaN speed and non-finite end",
                   "[obstacles][validate]", float, double) {
  using S = TestType;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  ObstacleTrack<S> tr;
  tr.moving = true;
  tr.end = Vec3<S>(1, 2, 3);
  for (S bad : {S(0), S(-5), nan, std::numeric_limits<S>::infinity()}) {
    tr.speed = bad;
    INFO("speed " << bad);
    REQUIRE(iapf::validate(tr).size() == 1);
    CHECK(iapf::validate(tr)[0].path == "obstacle.motion.speed");
  }
  tr.speed = S(5);
  CHECK(iapf::validate(tr) .empty());
  tr.end.x() = nan;
  REQUIRE(iapf::validate(tr).size() == 1);
  CHECK(iapf::validate(tr)[0].path == "obstacle.motion.to");
  tr.moving = false;  // a static track ignores end and speed
  tr.speed = nan;
  CHECK(iapf::validate(tr) .empty());
  tr.body.radius = S(-1);  // but not its body
  REQUIRE(iapf::validate(tr, "obstacles[4]").size() == 1);
  CHECK(iapf::validate(tr, "obstacles[4]")[0].path == "obstacles[4].radius");
}

// =============================================================================================
// Obstacle accessors

TEMPLATE_TEST_CASE(
    "geometric_centre is the sphere centre, the cylinder mid-axis, the hemisphere "
    "base centre, and speed() is |velocity|",
    "[obstacles]", float, double) {
  using S = TestType;
  Obstacle<S> o;
  o.position = Vec3<S>(50, 382, 0);
  o.radius = S(10);
  o.height = S(120);
  o.velocity = Vec3<S>(3, 4, 0);
  CHECK(o.geometric_centre() == o.position);
  CHECK(o.speed() == S(5));
  o.shape = ObstacleShape::cylinder;
  CHECK(o.geometric_centre() == Vec3<S>(50, 382, 60));
  o.shape = ObstacleShape::hemisphere;
  CHECK(o.geometric_centre() == o.position);
}

// =============================================================================================
// closest_surface_point

TEMPLATE_TEST_CASE(
    "closest_surface_point: signed distance equals the reference distance, the "
    "point is on the surface, the normal is unit and p = point + d n, in every "
    "region of every shape",
    "[obstacles][closest]", float, double) {
  using S = TestType;
  const auto seen = for_random_points<S>(kSeed, [&](const Obstacle<S>& o, const Vec3<S>& p) {
    const SurfacePoint<S> sp = iapf::closest_surface_point(o, p);
    const L unit = L(eps<S>()) * scale_of(o, p);
    const L tol = 16 * unit;
    const VL pw = wide(p);
    INFO(describe(o, p) << " region " << region_name(region_of(o, pw)));
    REQUIRE(all_finite(sp));
    const L ref = ref_sd(o, pw);
    const L e_sd = std::fabs(L(sp.signed_distance) - ref);
    const L e_surface = std::fabs(ref_sd(o, wide(sp.point)));
    const L e_recon = (wide(sp.point) + L(sp.signed_distance) * wide(sp.normal) - pw).norm();
    CHECK(e_sd <= tol);
    CHECK(e_surface <= tol);  // the reference signed distance vanishes on the surface
    CHECK(std::fabs(wide(sp.normal).norm() - 1) <= 4 * L(eps<S>()));
    // Together with the two checks above this pins the nearest point: a surface point at the
    // nearest distance, in the direction of the normal.
    CHECK(e_recon <= tol);
  });
  require_coverage(seen);
}

TEMPLATE_TEST_CASE(
    "sphere: closest_surface_point distance equals |p - c| - R at random points "
    "inside and outside, and the point is c + R (p - c)/|p - c|",
    "[obstacles][closest]", float, double) {
  using S = TestType;
  std::mt19937 g(kSeed + 1);
  for (int k = 0; k < 4; ++k) {
    const Obstacle<S> o = random_obstacle<S>(g, ObstacleShape::sphere);
    for (const Vec3<S>& p : random_points(g, o, 1000, 500, 50)) {
      const SurfacePoint<S> sp = iapf::closest_surface_point(o, p);
      const VL c = wide(o.position), pw = wide(p);
      const L tol = 16 * L(eps<S>()) * scale_of(o, p);
      INFO(describe(o, p));
      CHECK(std::fabs(L(sp.signed_distance) - ((pw - c).norm() - L(o.radius))) <= tol);
      CHECK((wide(sp.point) - (c + L(o.radius) * (pw - c).normalized())).norm() <= tol);
    }
  }
}

TEMPLATE_TEST_CASE(
    "cylinder: closest_surface_point equals the per-region definition on the side, "
    "caps, rims and inside",
    "[obstacles][closest]", float, double) {
  using S = TestType;
  // Per region the nearest point follows from the definition: clamp the radial coordinate to
  // [0, R] and the height to [0, H] outside; inside, move to the nearest of the three faces.
  std::mt19937 g(kSeed + 2);
  std::array<int, kRegionCount> seen{};
  for (int k = 0; k < 6; ++k) {
    const Obstacle<S> o = random_obstacle<S>(g, ObstacleShape::cylinder);
    const VL b = wide(o.position);
    const L R = o.radius, H = o.height;
    for (const Vec3<S>& p : random_points(g, o, 800, 600, 30)) {
      const VL q = wide(p) - b;
      const L rho = std::hypot(q.x(), q.y());
      const VL radial = rho > 0 ? VL(q.x() / rho, q.y() / rho, 0) : VL(1, 0, 0);
      const Region r = region_of(o, wide(p));
      ++seen[r];
      VL x;  // expected nearest point, local
      switch (r) {
        case kCylSide:
          x = R * radial + VL(0, 0, q.z());
          break;
        case kCylTopCap:
          x = VL(q.x(), q.y(), H);
          break;
        case kCylBottomCap:
          x = VL(q.x(), q.y(), 0);
          break;
        case kCylTopRim:
          x = R * radial + VL(0, 0, H);
          break;
        case kCylBottomRim:
          x = R * radial;
          break;
        case kCylInSide:
          x = R * radial + VL(0, 0, q.z());
          break;
        case kCylInTop:
          x = VL(q.x(), q.y(), H);
          break;
        default:
          x = VL(q.x(), q.y(), 0);
          break;
      }
      const bool inside = r >= kCylInSide;
      const L d = (q - x).norm() * (inside ? -1 : 1);
      const SurfacePoint<S> sp = iapf::closest_surface_point(o, p);
      const L tol = 16 * L(eps<S>()) * scale_of(o, p);
      INFO(describe(o, p) << " region " << region_name(r));
      CHECK(std::fabs(L(sp.signed_distance) - d) <= tol);
      // Inside, two faces can be nearly equally near; the point is then any of them (its
      // distance is checked above). Elsewhere the nearest point is unique and well-conditioned.
      const L gap = inside ? std::min({std::fabs((R - rho) - (H - q.z())),
                                       std::fabs((R - rho) - q.z()), std::fabs(H - 2 * q.z())})
                           : L(1);
      if (gap > 2 * tol && rho > 1e-3L * R)
        CHECK((wide(sp.point) - b - x).norm() <= tol * (1 + R / rho));
    }
  }
  for (int r = kCylSide; r <= kCylInBottom; ++r) {
    INFO(region_name(r));
    CHECK(seen[r] >= kMinPerRegion);
  }
}

namespace {

// A dense sampling of the unit hemisphere's surface and the largest distance from any surface
// point to its nearest sample. Dome on a (theta, phi) grid: a surface point is within half a step
// of a sample in each angle, so within the arc pi/(4 n_theta) + sin(theta) pi / n_phi. Base disk
// on a (rho, phi) grid: within 1/(2 n_rho) + pi/n_phi. Chords are shorter than arcs.
struct HemisphereSamples {
  static constexpr int n_theta = 96, n_phi = 384, n_rho = 96;
  std::vector<Vec3<double>> pts;
  double spacing = 0;
  HemisphereSamples() {
    for (int i = 0; i <= n_theta; ++i) {
      const double th = (kPi / 2) * i / n_theta;
      for (int j = 0; j < n_phi; ++j) {
        const double ph = 2 * kPi * j / n_phi;
        pts.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      }
    }
    for (int i = 0; i < n_rho; ++i) {
      const double rho = double(i) / n_rho;
      for (int j = 0; j < n_phi; ++j) {
        const double ph = 2 * kPi * j / n_phi;
        pts.emplace_back(rho * std::cos(ph), rho * std::sin(ph), 0);
      }
    }
    spacing = std::max(kPi / (4 * n_theta) + kPi / n_phi, 1.0 / (2 * n_rho) + kPi / n_phi);
  }
  double distance(const Vec3<double>& q) const {  // q in units of the radius
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : pts) best = std::min(best, (q - s).squaredNorm());
    return std::sqrt(best);
  }
};

}  // namespace

TEMPLATE_TEST_CASE(
    "hemisphere: |signed distance| matches a dense brute-force surface sampling "
    "within the sampling spacing, and no sample is nearer than the claimed point",
    "[obstacles][closest]", float, double) {
  using S = TestType;
  static const HemisphereSamples samples;
  std::mt19937 g(kSeed + 3);
  std::array<int, kRegionCount> seen{};
  for (int k = 0; k < 3; ++k) {
    const Obstacle<S> o = random_obstacle<S>(g, ObstacleShape::hemisphere);
    const double R = o.radius;
    for (const Vec3<S>& p : random_points(g, o, 300, 150, 10)) {
      ++seen[region_of(o, wide(p))];
      const Vec3<double> q = (p.template cast<double>() - o.position.template cast<double>()) / R;
      const double brute = R * samples.distance(q);
      const SurfacePoint<S> sp = iapf::closest_surface_point(o, p);
      const double d = std::fabs(double(sp.signed_distance));
      // Sampled points lie on the surface, so brute >= true distance; the nearest true surface
      // point has a sample within spacing R, so brute <= true distance + spacing R.
      const double tol = 16 * double(eps<S>()) * double(scale_of(o, p)) + 1e-12 * R;
      INFO(describe(o, p) << " brute " << brute << " d " << d);
      CHECK(d <= brute + tol);
      CHECK(d >= brute - samples.spacing * R - tol);
    }
  }
  for (int r = kHemiDome; r <= kHemiInBase; ++r) {
    INFO(region_name(r));
    CHECK(seen[r] >= 10);
  }
}

TEMPLATE_TEST_CASE(
    "hemisphere: closest_surface_point equals the exact per-region nearest point "
    "on the dome, base disk, rim, below ground and inside",
    "[obstacles][closest]", float, double) {
  using S = TestType;
  std::mt19937 g(kSeed + 4);
  std::array<int, kRegionCount> seen{};
  for (int k = 0; k < 6; ++k) {
    const Obstacle<S> o = random_obstacle<S>(g, ObstacleShape::hemisphere);
    const VL c = wide(o.position);
    const L R = o.radius;
    for (const Vec3<S>& p : random_points(g, o, 800, 600, 30)) {
      const VL q = wide(p) - c;
      const L rho = std::hypot(q.x(), q.y());
      const Region r = region_of(o, wide(p));
      ++seen[r];
      VL x, n;  // expected nearest point (local) and outward normal there
      switch (r) {
        case kHemiDome:
        case kHemiInDome:
          x = R * q.normalized();
          n = q.normalized();
          break;
        case kHemiBelowRim:
          x = R * VL(q.x() / rho, q.y() / rho, 0);
          n = (q - x).normalized();
          break;
        default:
          x = VL(q.x(), q.y(), 0);
          n = VL(0, 0, -1);
          break;  // base disk, inside/base
      }
      const bool inside = r == kHemiInDome || r == kHemiInBase;
      const SurfacePoint<S> sp = iapf::closest_surface_point(o, p);
      const L unit = L(eps<S>()) * scale_of(o, p);
      const L tol = 16 * unit;
      INFO(describe(o, p) << " region " << region_name(r));
      CHECK(std::fabs(L(sp.signed_distance) - (q - x).norm() * (inside ? -1 : 1)) <= tol);
      const bool tie = inside && std::fabs((R - q.norm()) - q.z()) <= 2 * tol;
      if (!tie && q.norm() > 1e-3L * R) {
        CHECK((wide(sp.point) - c - x).norm() <= tol * (1 + R / q.norm()));
        // The normal's direction error is the point error over the lever arm: |q| for dome
        // normals, the distance for a rim normal (which points from the rim to p).
        const L lever = r == kHemiBelowRim ? std::fabs(L(sp.signed_distance)) : q.norm();
        if (lever > tol) CHECK((wide(sp.normal) - n).norm() <= 4 * tol / lever + 4 * L(eps<S>()));
      }
    }
  }
  for (int r = kHemiDome; r <= kHemiInBase; ++r) {
    INFO(region_name(r));
    CHECK(seen[r] >= kMinPerRegion);
  }
}

TEMPLATE_TEST_CASE("closest_surface_point at degenerate points gives the documented fixed choices",
                   "[obstacles][closest]", float, double) {
  using S = TestType;
  Obstacle<S> o;
  o.position = Vec3<S>(10, -20, 30);
  o.radius = S(5);
  o.height = S(40);

  // Sphere centre: every direction is nearest; +z.
  SurfacePoint<S> sp = iapf::closest_surface_point(o, o.position);
  CHECK(sp.normal == Vec3<S>::UnitZ());
  CHECK(sp.signed_distance == S(-5));
  CHECK(sp.point == Vec3<S>(10, -20, 35));

  // Cylinder axis, side nearest (mid-height, R < H/2): normal +x.
  o.shape = ObstacleShape::cylinder;
  sp = iapf::closest_surface_point(o, Vec3<S>(10, -20, 50));
  CHECK(sp.normal == Vec3<S>::UnitX());
  CHECK(sp.signed_distance == S(-5));
  CHECK(sp.point == Vec3<S>(15, -20, 50));
  // Equidistant from top and side: the top cap wins (documented tie order).
  sp = iapf::closest_surface_point(o, Vec3<S>(10, -20, 65));
  CHECK(sp.normal == Vec3<S>::UnitZ());
  CHECK(sp.signed_distance == S(-5));
  // Exactly on the surface: distance 0.
  CHECK(iapf::closest_surface_point(o, Vec3<S>(15, -20, 50)).signed_distance == S(0));
  CHECK(iapf::closest_surface_point(o, Vec3<S>(12, -20, 70)).signed_distance == S(0));
  CHECK(iapf::closest_surface_point(o, Vec3<S>(15, -20, 70)).signed_distance == S(0));  // rim

  // Hemisphere base centre: on the base disk, distance 0, normal -z.
  o.shape = ObstacleShape::hemisphere;
  sp = iapf::closest_surface_point(o, o.position);
  CHECK(sp.signed_distance == S(0));
  CHECK(sp.normal == -Vec3<S>::UnitZ());
  // On the rim from below at 45 degrees: distance sqrt(2), normal (1, 0, -1)/sqrt(2).
  sp = iapf::closest_surface_point(o, Vec3<S>(16, -20, 29));
  CHECK(sp.signed_distance == Approx(std::sqrt(2.0)).epsilon(8 * eps<S>()));
  CHECK((sp.normal - Vec3<S>(1, 0, -1).normalized()).norm() <= 8 * eps<S>());
  CHECK((sp.point - Vec3<S>(15, -20, 30)).norm() <= 8 * eps<S>() * 30);
}

TEMPLATE_TEST_CASE("queries stay finite with a unit normal for huge and extreme coordinates",
                   "[obstacles][closest]", float, double) {
  using S = TestType;
  check_extreme_points<S>(
      [](const Obstacle<S>& o, const Vec3<S>& p) { return iapf::closest_surface_point(o, p); });
  check_extreme_points<S>(
      [](const Obstacle<S>& o, const Vec3<S>& p) { return iapf::centre_line_surface_point(o, p); });
  for (ObstacleShape shape : kShapes) {
    Obstacle<S> o;
    o.shape = shape;
    o.position = Vec3<S>(100, 200, 0);
    o.radius = S(20);
    o.height = S(50);
    // An obstacle larger than far_length: the far field rescales by a power of two, which is
    // exact, so the answer still matches the reference.
    Obstacle<S> huge = o;
    huge.radius = 2 * iapf::detail::far_length<S>();
    const Vec3<S> p = huge.radius * Vec3<S>(3, 1, -2);
    const SurfacePoint<S> sp = iapf::closest_surface_point(huge, p);
    INFO(describe(huge, p));
    CHECK(std::fabs(L(sp.signed_distance) - ref_sd(huge, wide(p))) <=
          16 * L(eps<S>()) * 3 * L(huge.radius));
    CHECK(std::fabs(ref_sd(huge, wide(sp.point))) <= 16 * L(eps<S>()) * 3 * L(huge.radius));
  }
}

// =============================================================================================
// centre_line_surface_point

TEMPLATE_TEST_CASE(
    "centre_line_surface_point lies on the surface and on the line from p to the "
    "geometric centre, with signed distance +-|p - point|, in every region",
    "[obstacles][centre_line]", float, double) {
  using S = TestType;
  const auto seen = for_random_points<S>(kSeed + 6, [&](const Obstacle<S>& o, const Vec3<S>& p) {
    const SurfacePoint<S> cl = iapf::centre_line_surface_point(o, p);
    const SurfacePoint<S> cp = iapf::closest_surface_point(o, p);
    const VL pw = wide(p), xo = ref_centre(o), x = wide(cl.point);
    const L unit = L(eps<S>()) * scale_of(o, p);
    const L tol = 16 * unit;
    INFO(describe(o, p) << " region " << region_name(region_of(o, pw)));
    REQUIRE(all_finite(cl));
    CHECK(std::fabs(wide(cl.normal).norm() - 1) <= 4 * L(eps<S>()));
    CHECK(std::fabs(ref_sd(o, x)) <= tol);  // on the surface
    CHECK(std::fabs(std::fabs(L(cl.signed_distance)) - (pw - x).norm()) <= tol);
    const L ref = ref_sd(o, pw);
    if (std::fabs(ref) > tol) CHECK((cl.signed_distance > S(0)) == (ref > 0));
    // Never nearer than the nearest point.
    CHECK(std::fabs(L(cl.signed_distance)) >= std::fabs(L(cp.signed_distance)) - tol);

    const L lever = (pw - xo).norm();
    if (lever <= 1e-3L * L(o.radius)) return;  // near x_o the direction itself is ill-defined
    // The library's direction p - x_o carries an absolute error ~ tol; at the surface that moves
    // the point by tol times |point - x_o| / |p - x_o|.
    const L tol_cl = tol * (1 + (x - xo).norm() / lever);
    const VL ref_x = ref_centre_line_point(o, pw);
    CHECK((x - ref_x).norm() <= tol_cl);
    // On the segment p..x_o (outside) or on its continuation beyond p (inside).
    if (ref > tol) CHECK((pw - x).norm() + (x - xo).norm() <= lever + tol_cl);
    if (ref < -tol) CHECK((x - xo).norm() - (pw - x).norm() - lever >= -tol_cl);

    // The normal is the outward normal of the feature the point lies on (skip rims: two
    // features within tolerance).
    const VL q = x - wide(o.position);
    const L R = o.radius, rho = std::hypot(q.x(), q.y());
    VL n;
    bool unique = true;
    switch (o.shape) {
      case ObstacleShape::cylinder: {
        const L H = o.height;
        const bool cap = std::fabs(q.z() - H) <= tol_cl || std::fabs(q.z()) <= tol_cl;
        const bool side = std::fabs(rho - R) <= tol_cl;
        unique = cap != side;
        n = cap ? VL(0, 0, q.z() > H / 2 ? 1 : -1) : VL(q.x() / rho, q.y() / rho, 0);
        break;
      }
      case ObstacleShape::hemisphere:
        unique = q.z() > tol_cl || rho < R - tol_cl;
        n = q.z() > tol_cl ? VL(q / R) : VL(0, 0, -1);
        break;
      default:
        n = q / R;
    }
    // Direction error of a radial normal: point error over its radius.
    if (unique) CHECK((wide(cl.normal) - n).norm() <= 4 * tol_cl / R + 4 * L(eps<S>()));
  });
  require_coverage(seen);
}

TEMPLATE_TEST_CASE("centre_line_surface_point equals closest_surface_point for spheres",
                   "[obstacles][centre_line]", float, double) {
  using S = TestType;
  std::mt19937 g(kSeed + 7);
  for (int k = 0; k < 4; ++k) {
    const Obstacle<S> o = random_obstacle<S>(g, ObstacleShape::sphere);
    for (const Vec3<S>& p : random_points(g, o, 1000, 500, 50)) {
      const SurfacePoint<S> a = iapf::closest_surface_point(o, p);
      const SurfacePoint<S> c = iapf::centre_line_surface_point(o, p);
      const S tol = S(16) * eps<S>() * S(scale_of(o, p));
      CHECK((a.point - c.point).norm() <= tol);
      CHECK((a.normal - c.normal).norm() <= 4 * eps<S>());
      CHECK(std::fabs(a.signed_distance - c.signed_distance) <= tol);
    }
  }
}

TEMPLATE_TEST_CASE(
    "centre_line_surface_point: documented choices at the centre and below a "
    "hemisphere, and rays through cylinder caps and side",
    "[obstacles][centre_line]", float, double) {
  using S = TestType;
  Obstacle<S> o;
  o.shape = ObstacleShape::cylinder;
  o.position = Vec3<S>(50, 382, 0);
  o.radius = S(10);
  o.height = S(100);
  // At x_o: direction +z, the top cap centre, H/2 inside.
  SurfacePoint<S> sp = iapf::centre_line_surface_point(o, o.geometric_centre());
  CHECK(sp.point == Vec3<S>(50, 382, 100));
  CHECK(sp.normal == Vec3<S>::UnitZ());
  CHECK(sp.signed_distance == S(-50));
  // Straight above: through the top cap; sideways: through the side.
  sp = iapf::centre_line_surface_point(o, Vec3<S>(50, 382, 130));
  CHECK(sp.point == Vec3<S>(50, 382, 100));
  CHECK(sp.signed_distance == S(30));
  sp = iapf::centre_line_surface_point(o, Vec3<S>(50, 402, 50));
  CHECK(sp.point == Vec3<S>(50, 392, 50));
  CHECK(sp.normal == Vec3<S>::UnitY());
  CHECK(sp.signed_distance == S(10));
  // From (rho, z) = (40, 90), above the cap plane's reach: the line to x_o = (0, 50) crosses
  // rho = 10 at z = 60, on the side (the closest point would be on the top rim).
  sp = iapf::centre_line_surface_point(o, Vec3<S>(90, 382, 90));
  CHECK((sp.point - Vec3<S>(60, 382, 60)).norm() <= 64 * eps<S>() * 400);
  CHECK(sp.normal == Vec3<S>::UnitX());

  o.shape = ObstacleShape::hemisphere;
  o.radius = S(20);
  // Below the base plane the segment meets the solid only at x_o, the base centre.
  sp = iapf::centre_line_surface_point(o, Vec3<S>(60, 390, -5));
  CHECK(sp.point == o.position);
  CHECK(sp.normal == -Vec3<S>::UnitZ());
  CHECK(sp.signed_distance == Approx(Vec3<double>(10, 8, -5).norm()).epsilon(8 * eps<S>()));
  // Above it, the dome along the radius; at x_o itself, the dome top.
  sp = iapf::centre_line_surface_point(o, Vec3<S>(50, 382 + 30, 40));
  CHECK((sp.point - Vec3<S>(50, 382 + 12, 16)).norm() <= 16 * eps<S>() * 400);
  CHECK(sp.signed_distance == Approx(30).epsilon(8 * eps<S>()));
  sp = iapf::centre_line_surface_point(o, o.position);
  CHECK(sp.point == Vec3<S>(50, 382, 20));
  CHECK(sp.normal == Vec3<S>::UnitZ());
  CHECK(sp.signed_distance == S(-20));
}

// =============================================================================================
// ObstacleTrack

TEMPLATE_TEST_CASE(
    "ObstacleTrack::at: the paper's moving sphere starts at its start, moves at "
    "constant velocity, reaches its end after |end - start|/speed and stops there",
    "[obstacles][track]", float, double) {
  using S = TestType;
  ObstacleTrack<S> tr;
  tr.body.shape = ObstacleShape::sphere;
  tr.body.position = Vec3<S>(120, 25, 95);
  tr.body.radius = S(10);
  tr.moving = true;
  tr.end = Vec3<S>(25, 120, 95);
  tr.speed = S(5);
  REQUIRE(iapf::validate(tr).empty());

  const Vec3<S> delta = tr.end - tr.body.position;
  const S duration = delta.norm() / tr.speed;  // 95 sqrt(2) / 5 = 26.87 s
  CHECK(duration == Approx(95 * std::sqrt(2.0) / 5).epsilon(4 * eps<S>()));
  const Vec3<S> v = delta.normalized() * tr.speed;
  const S tol = 16 * eps<S>() * S(200);  // coordinates up to ~200 m

  const Obstacle<S> o0 = tr.at(S(0));
  CHECK(o0.position == tr.body.position);
  CHECK((o0.velocity - v).norm() <= 4 * eps<S>() * tr.speed);
  CHECK(o0.speed() == Approx(5).epsilon(4 * eps<S>()));
  CHECK(o0.shape == ObstacleShape::sphere);
  CHECK(o0.radius == S(10));

  // Constant velocity: equal displacements in equal times, and velocity * dt between samples.
  for (S t : {S(1), S(5.5), S(13), S(20), S(26.5)}) {
    const Obstacle<S> a = tr.at(t);
    CHECK((a.position - (tr.body.position + v * t)).norm() <= tol);
    CHECK((a.velocity - v).norm() <= 4 * eps<S>() * tr.speed);
    const Obstacle<S> b = tr.at(t + S(0.25));
    CHECK((b.position - a.position - v * S(0.25)).norm() <= tol);
  }
  // Arrival and afterwards: at end, at rest.
  for (S t : {duration, duration * (1 + 8 * eps<S>()), S(27), S(100), S(1e9),
              std::numeric_limits<S>::infinity()}) {
    const Obstacle<S> a = tr.at(t);
    INFO("t " << t);
    CHECK(a.position == tr.end);
    CHECK(a.velocity == Vec3<S>::Zero());
  }
  // Just before arrival it is still moving, within one step of the end.
  const Obstacle<S> before = tr.at(duration * (1 - 8 * eps<S>()));
  CHECK((before.velocity - v).norm() <= 4 * eps<S>() * tr.speed);
  CHECK((before.position - tr.end).norm() <= tol);
  // Negative and NaN times count as 0.
  CHECK(tr.at(S(-3)).position == tr.body.position);
  CHECK(tr.at(std::numeric_limits<S>::quiet_NaN()).position == tr.body.position);
}

TEMPLATE_TEST_CASE(
    "ObstacleTrack::at: a static track stays put with zero velocity, and a zero-length "
    "path is already at rest",
    "[obstacles][track]", float, double) {
  using S = TestType;
  ObstacleTrack<S> tr;
  tr.body.shape = ObstacleShape::cylinder;
  tr.body.position = Vec3<S>(50, 382, 0);
  tr.body.radius = S(12);
  tr.body.height = S(150);
  tr.body.velocity = Vec3<S>(1, 2, 3);  // ignored: at() fills the velocity in
  tr.end = Vec3<S>(0, 0, 0);            // ignored when static
  tr.speed = S(7);
  for (S t : {S(0), S(1), S(1e6)}) {
    const Obstacle<S> o = tr.at(t);
    CHECK(o.position == tr.body.position);
    CHECK(o.velocity == Vec3<S>::Zero());
    CHECK(o.height == S(150));
  }
  tr.moving = true;
  tr.end = tr.body.position;
  REQUIRE(iapf::validate(tr).empty());
  CHECK(tr.at(S(0)).position == tr.end);
  CHECK(tr.at(S(0)).velocity == Vec3<S>::Zero());
}

TEST_CASE("the queries are noexcept", "[obstacles]") {
  const Obstacle<double> o;
  const Vec3<double> p = Vec3<double>::Zero();
  STATIC_REQUIRE(noexcept(iapf::closest_surface_point(o, p)));
  STATIC_REQUIRE(noexcept(iapf::centre_line_surface_point(o, p)));
  STATIC_REQUIRE(noexcept(std::declval<const ObstacleTrack<float>&>().at(1.f)));
  STATIC_REQUIRE(std::is_aggregate_v<Obstacle<float>>);
  STATIC_REQUIRE(std::is_aggregate_v<ObstacleTrack<double>>);
}

// =============================================================================================
// Bounding boxes (the broadphase's culling)

using iapf::Box3;

TEST_CASE("an obstacle's bounding box holds its whole surface", "[broadphase]") {
  std::mt19937_64 g(8);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int k = 0; k < 3000; ++k) {
    Obstacle<double> o;
    o.shape = static_cast<ObstacleShape>(k % 3);
    o.position = {u(g), u(g), u(g)};
    o.radius = 1 + std::abs(u(g)) / 4;
    o.height = 1 + std::abs(u(g));
    const Box3<double> box = bounding_box(o);
    // The closest surface point of any outside point lies on the surface, hence in the box; and
    // the box distance never exceeds the surface distance (what makes culling conservative).
    const Vec3<double> p(u(g) * 2, u(g) * 2, u(g) * 2);
    const SurfacePoint<double> sp = closest_surface_point(o, p);
    CHECK(box.inflated(1e-9).squared_distance(sp.point) == 0.0);
    if (sp.signed_distance > 0)
      CHECK(std::sqrt(box.squared_distance(p)) <= sp.signed_distance + 1e-9);
  }
}
