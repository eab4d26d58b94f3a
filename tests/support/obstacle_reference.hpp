// Independent reference geometry for the obstacle queries, shared by tests/test_obstacles.cpp
// (closed form) and tests/fcl/test_distance.cpp (FCL): signed distances, nearest points and
// Voronoi regions written from the definitions in long double, and seeded random points in every
// region. See tests/test_obstacles.cpp for the tolerance argument.
#pragma once

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "iapf/obstacles.hpp"

namespace iapf_test {


using iapf::Obstacle;
using iapf::ObstacleShape;
using iapf::ObstacleTrack;
using iapf::SurfacePoint;
using iapf::Vec3;
using L = long double;
using VL = Eigen::Matrix<long double, 3, 1>;

inline constexpr L kPi = 3.141592653589793238462643383279502884L;
inline constexpr std::uint32_t kSeed = 20240611u;

template <class S>
inline VL wide(const Vec3<S>& v) {
  return v.template cast<L>();
}

template <class S>
S eps() {
  return std::numeric_limits<S>::epsilon();
}

// ---------------------------------------------------------------------------------------------
// Reference geometry in long double, written from the definitions, not from the library's code.

// Signed distance to a ball.
inline L ref_sd_sphere(const VL& c, L R, const VL& p) { return (p - c).norm() - R; }

// The cylinder is the rectangle |rho| <= R, 0 <= z <= H of the (rho, z) half-plane, rotated about
// the axis: its signed distance is that of a 2D box (outside: length of the clamped excess;
// inside: minus the smallest slack).
inline L ref_sd_cylinder(const VL& b, L R, L H, const VL& p) {
  const L rho = std::hypot(p.x() - b.x(), p.y() - b.y());
  const L ex = rho - R;
  const L ez = std::fabs(p.z() - b.z() - H / 2) - H / 2;
  return std::hypot(std::max(ex, L(0)), std::max(ez, L(0))) + std::min(std::max(ex, ez), L(0));
}

// Hemisphere {|q| <= R, z >= 0}, per region in the (rho, z) half-plane: below the base plane the
// nearest point of the solid is in the base disk; above it, outside the ball, it is the ball's
// nearest point; inside, the nearer of dome and base plane.
inline L ref_sd_hemisphere(const VL& c, L R, const VL& p) {
  const L rho = std::hypot(p.x() - c.x(), p.y() - c.y());
  const L z = p.z() - c.z();
  if (z < 0) return std::hypot(std::max(rho - R, L(0)), z);
  const L n = std::hypot(rho, z);
  if (n > R) return n - R;
  return -std::min(R - n, z);
}

// Signed distance in obstacle-local coordinates q = p - position.
template <class S>
inline L ref_sd_local(const Obstacle<S>& o, const VL& q) {
  const VL zero = VL::Zero();
  switch (o.shape) {
    case ObstacleShape::cylinder:
      return ref_sd_cylinder(zero, L(o.radius), L(o.height), q);
    case ObstacleShape::hemisphere:
      return ref_sd_hemisphere(zero, L(o.radius), q);
    default:
      return ref_sd_sphere(zero, L(o.radius), q);
  }
}

template <class S>
inline L ref_sd(const Obstacle<S>& o, const VL& p) {
  return ref_sd_local(o, VL(p - wide(o.position)));
}

template <class S>
inline VL ref_centre(const Obstacle<S>& o) {
  VL c = wide(o.position);
  if (o.shape == ObstacleShape::cylinder) c.z() += L(o.height) / 2;
  return c;
}

// The centre-line point by bisection on "inside the solid" along the ray from x_o through p: no
// ray-shape algebra at all. The solid is convex and x_o lies in it, so the indicator along the ray
// is inside on [0, s*] and outside after s*. Local coordinates, so that a step along a ray that
// grazes the hemisphere's base plane is not lost in the rounding of the obstacle's position.
template <class S>
inline VL ref_centre_line_point(const Obstacle<S>& o, const VL& p) {
  const VL xo = ref_centre(o) - wide(o.position);
  const VL d = p - wide(o.position) - xo;
  const L reach = 4 * (L(o.radius) + L(o.height)) / d.norm() + 2;  // beyond the obstacle
  const L s_max = ref_sd(o, p) > 0 ? L(1) : reach;
  L lo = 0, hi = s_max;
  for (int i = 0; i < 100; ++i) {
    const L mid = (lo + hi) / 2;
    (ref_sd_local(o, VL(xo + mid * d)) <= 0 ? lo : hi) = mid;
  }
  return wide(o.position) + xo + lo * d;
}

// ---------------------------------------------------------------------------------------------
// Regions (Voronoi regions of the surface features, plus the inside zones), for coverage counts.
enum Region {
  kSphereOut,
  kSphereIn,
  kCylSide,
  kCylTopCap,
  kCylBottomCap,
  kCylTopRim,
  kCylBottomRim,
  kCylInSide,
  kCylInTop,
  kCylInBottom,
  kHemiDome,
  kHemiBaseDisk,
  kHemiBelowRim,
  kHemiInDome,
  kHemiInBase,
  kRegionCount
};

inline const char* region_name(int r) {
  static const char* names[kRegionCount] = {
      "sphere outside",         "sphere inside",          "cylinder side",
      "cylinder top cap",       "cylinder bottom cap",    "cylinder top rim",
      "cylinder bottom rim",    "cylinder inside/side",   "cylinder inside/top",
      "cylinder inside/bottom", "hemisphere dome",        "hemisphere base disk",
      "hemisphere rim (below)", "hemisphere inside/dome", "hemisphere inside/base"};
  return names[r];
}

template <class S>
Region region_of(const Obstacle<S>& o, const VL& p) {
  const VL q = p - wide(o.position);
  const L R = o.radius;
  const L rho = std::hypot(q.x(), q.y());
  switch (o.shape) {
    case ObstacleShape::cylinder: {
      const L H = o.height;
      if (rho > R) return q.z() > H ? kCylTopRim : (q.z() < 0 ? kCylBottomRim : kCylSide);
      if (q.z() > H) return kCylTopCap;
      if (q.z() < 0) return kCylBottomCap;
      const L side = R - rho, top = H - q.z(), bottom = q.z();
      if (top <= side && top <= bottom) return kCylInTop;
      return side <= bottom ? kCylInSide : kCylInBottom;
    }
    case ObstacleShape::hemisphere:
      if (q.z() < 0) return rho > R ? kHemiBelowRim : kHemiBaseDisk;
      if (q.norm() > R) return kHemiDome;
      return R - q.norm() <= q.z() ? kHemiInDome : kHemiInBase;
    default:
      return q.norm() > R ? kSphereOut : kSphereIn;
  }
}

// ---------------------------------------------------------------------------------------------
// Random obstacles and points. Positions within the paper's 500 m box, radii 0.5..60 m, heights
// 1..200 m. Points: uniform in a box around the obstacle (all regions), points offset from a
// random surface point along its normal by +-R 10^U(-6,0) (both sides of every feature), and a
// few far away.

template <class S>
Obstacle<S> random_obstacle(std::mt19937& g, ObstacleShape shape) {
  std::uniform_real_distribution<double> pos(-500, 500), zpos(-50, 150), lg(0, 1);
  Obstacle<S> o;
  o.shape = shape;
  o.position = Vec3<S>(S(pos(g)), S(pos(g)), S(zpos(g)));
  o.radius = S(0.5 * std::pow(120.0, lg(g)));
  o.height = S(1.0 * std::pow(200.0, lg(g)));
  return o;
}

// A random surface point (local coordinates) and an outward normal there.
template <class S>
inline void random_surface_point(std::mt19937& g, const Obstacle<S>& o, VL* x, VL* n) {
  std::uniform_real_distribution<double> u(0, 1);
  const L R = o.radius;
  const L phi = 2 * kPi * u(g);
  const VL radial(std::cos(phi), std::sin(phi), 0);
  switch (o.shape) {
    case ObstacleShape::cylinder: {
      const L H = o.height;
      const double pick = u(g);
      if (pick < 0.4) {  // side
        *x = R * radial + VL(0, 0, H * u(g));
        *n = radial;
      } else if (pick < 0.8) {  // a cap
        const bool top = pick < 0.6;
        *x = R * std::sqrt(L(u(g))) * radial + VL(0, 0, top ? H : 0);
        *n = VL(0, 0, top ? 1 : -1);
      } else {  // a rim, normal anywhere in its quarter circle of normals
        const bool top = pick < 0.9;
        const L a = kPi / 2 * u(g);
        *x = R * radial + VL(0, 0, top ? H : 0);
        *n = std::cos(a) * radial + VL(0, 0, (top ? 1 : -1) * std::sin(a));
      }
      return;
    }
    case ObstacleShape::hemisphere: {
      const double pick = u(g);
      if (pick < 0.5) {  // dome
        const L theta = std::acos(L(u(g)));
        *x = R * (std::sin(theta) * radial + VL(0, 0, std::cos(theta)));
        *n = *x / R;
      } else if (pick < 0.8) {  // base disk
        *x = R * std::sqrt(L(u(g))) * radial;
        *n = VL(0, 0, -1);
      } else {  // rim: normals from horizontal to straight down
        const L a = kPi / 2 * u(g);
        *x = R * radial;
        *n = std::cos(a) * radial - VL(0, 0, std::sin(a));
      }
      return;
    }
    default: {
      const L zc = 2 * L(u(g)) - 1;
      *x = R * (std::sqrt(1 - zc * zc) * radial + VL(0, 0, zc));
      *n = *x / R;
      return;
    }
  }
}

template <class S>
std::vector<Vec3<S>> random_points(std::mt19937& g, const Obstacle<S>& o, int n_box, int n_near,
                                   int n_far) {
  std::uniform_real_distribution<double> u(0, 1);
  const double R = o.radius;
  const double H = o.shape == ObstacleShape::cylinder ? double(o.height) : R;
  const double zlo = o.shape == ObstacleShape::sphere ? -2.5 * R : -1.5 * H;
  std::vector<Vec3<S>> pts;
  for (int i = 0; i < n_box; ++i) {
    const Vec3<double> q(R * (5 * u(g) - 2.5), R * (5 * u(g) - 2.5), zlo + (2.5 * H - zlo) * u(g));
    pts.push_back((o.position.template cast<double>() + q).template cast<S>());
  }
  for (int i = 0; i < n_near; ++i) {
    VL x, nrm;
    random_surface_point(g, o, &x, &nrm);
    const L delta = L(R) * std::pow(L(10), L(-6 * u(g))) * (u(g) < 0.5 ? -1 : 1);
    pts.push_back((wide(o.position) + x + delta * nrm).template cast<S>());
  }
  for (int i = 0; i < n_far; ++i) {
    Vec3<double> dir(u(g) - 0.5, u(g) - 0.5, u(g) - 0.5);
    dir.normalize();
    pts.push_back(
        (o.position.template cast<double>() + (1e3 + 1e4 * u(g)) * dir).template cast<S>());
  }
  return pts;
}

template <class S>
inline L scale_of(const Obstacle<S>& o, const Vec3<S>& p) {
  L s = std::max({L(p.cwiseAbs().maxCoeff()), L(o.position.cwiseAbs().maxCoeff()), L(o.radius)});
  if (o.shape == ObstacleShape::cylinder) s = std::max(s, L(o.height));
  return s;
}

// A readable failure message.
template <class S>
std::string describe(const Obstacle<S>& o, const Vec3<S>& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "shape %d pos (%.9g %.9g %.9g) R %.9g H %.9g p (%.9g %.9g %.9g)",
                int(o.shape), double(o.position.x()), double(o.position.y()),
                double(o.position.z()), double(o.radius), double(o.height), double(p.x()),
                double(p.y()), double(p.z()));
  return buf;
}

inline constexpr int kBoxPoints = 3000;
inline constexpr int kNearPoints = 2000;
inline constexpr int kFarPoints = 200;
inline constexpr int kObstaclesPerShape = 8;  // the points are spread over this many random obstacles
inline constexpr int kMinPerRegion = 50;

const std::array<ObstacleShape, 3> kShapes = {ObstacleShape::sphere, ObstacleShape::cylinder,
                                              ObstacleShape::hemisphere};

// Runs `check(o, p)` over random obstacles of each shape and points in every region; returns the
// number of points seen per region.
template <class S, class Check>
std::array<int, kRegionCount> for_random_points(std::uint32_t seed, Check check) {
  std::mt19937 g(seed);
  std::array<int, kRegionCount> seen{};
  for (ObstacleShape shape : kShapes) {
    for (int k = 0; k < kObstaclesPerShape; ++k) {
      const Obstacle<S> o = random_obstacle<S>(g, shape);
      const auto pts =
          random_points(g, o, kBoxPoints / kObstaclesPerShape, kNearPoints / kObstaclesPerShape,
                        kFarPoints / kObstaclesPerShape);
      for (const Vec3<S>& p : pts) {
        ++seen[region_of(o, wide(p))];
        check(o, p);
      }
    }
  }
  return seen;
}

inline void require_coverage(const std::array<int, kRegionCount>& seen) {
  for (int r = 0; r < kRegionCount; ++r) {
    INFO("region " << region_name(r) << ": " << seen[r] << " points");
    CHECK(seen[r] >= kMinPerRegion);
  }
}

template <class S>
inline bool all_finite(const SurfacePoint<S>& s) {
  return iapf::detail::all_finite(s.point) && iapf::detail::all_finite(s.normal) &&
         std::isfinite(s.signed_distance);
}

/// The obstacle of the extreme-coordinate tests (a shape of Table 1's size at (100, 200, 0)), and
/// the far query points: every query(o, p) must stay finite with a unit normal, outside, and
/// return a point on the obstacle, not out at p.
template <class S, class Query>
void check_extreme_points(Query&& query) {
  const S big = std::numeric_limits<S>::max();
  for (ObstacleShape shape : kShapes) {
    Obstacle<S> o;
    o.shape = shape;
    o.position = Vec3<S>(100, 200, 0);
    o.radius = S(20);
    o.height = S(50);
    for (const Vec3<S>& p :
         {Vec3<S>(big, big, big), Vec3<S>(-big, S(0), big / 2), Vec3<S>(S(1e18), S(-3e18), S(2e18)),
          Vec3<S>(S(0), S(0), -big), Vec3<S>(S(1e30), S(1), S(1))}) {
      INFO(describe(o, p));
      const SurfacePoint<S> sp = query(o, p);
      CHECK(all_finite(sp));
      CHECK(std::fabs(sp.normal.norm() - S(1)) <= 4 * eps<S>());
      CHECK(sp.signed_distance > S(0));
      CHECK(std::fabs(ref_sd(o, wide(sp.point))) <= 16 * L(eps<S>()) * 200);
    }
  }
}

}  // namespace iapf_test
