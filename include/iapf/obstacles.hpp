// Obstacles of the paper's Sec. 5: sphere, vertical cylinder standing on the ground, hemisphere
// (a dome standing on the ground), each static or moving at constant speed.
//
// Conventions. World frame, z up, metres and seconds. `position` is the point Table 1 lists: the
// sphere centre, the centre of the cylinder's base disk, the centre of the hemisphere's base disk
// (Table 1 gives z = 0 for both grounded shapes). The geometric centre x_o of Eq. 20 is the sphere
// centre, the cylinder's mid-axis point and the hemisphere's base centre (the point Table 1 lists).
// A surface query returns x_op of Eq. 16-19, the unit outward normal there, and the signed distance
// d = |x_ui - x_op| (> 0 outside, < 0 inside) that Eq. 16-19 use:
//   closest_surface_point      Euclidean nearest surface point, exact closed form;
//   (closest_surface_point_fcl, the same through FCL, is in iapf/fcl/distance.hpp: this header
//   needs Eigen only);
//   centre_line_surface_point  the paper's literal x_op (text under Eq. 20): where the line from
//                              the UAV to x_o meets the surface.
// All queries are noexcept, allocation-free and total: every finite p gives a finite result with a
// unit normal. Obstacles are checked once, up front, by validate(); queries assume valid input.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "iapf/box.hpp"
#include "iapf/types.hpp"
#include "iapf/validation.hpp"

namespace iapf {

enum class ObstacleShape { sphere, cylinder, hemisphere };

/// The shape's name as scenario files and obstacles.csv spell it.
inline const char* to_string(ObstacleShape s) noexcept {
  switch (s) {
    case ObstacleShape::sphere:
      return "sphere";
    case ObstacleShape::cylinder:
      return "cylinder";
    case ObstacleShape::hemisphere:
      return "hemisphere";
  }
  return "?";
}

/// One obstacle at one instant. Plain aggregate; check it once with validate().
template <class S>
struct Obstacle {
  ObstacleShape shape = ObstacleShape::sphere;
  /// [m] sphere: centre. cylinder: centre of the base disk. hemisphere: centre of the base disk
  /// (= centre of the full sphere).
  Vec3<S> position = Vec3<S>::Zero();
  S radius = S(1);                     ///< [m] > 0
  S height = S(1);                     ///< [m] > 0, cylinder only (axis is +z from the base)
  Vec3<S> velocity = Vec3<S>::Zero();  ///< [m/s] current velocity; zero for a static obstacle

  /// x_o of Eq. 20: sphere centre; cylinder: axis point at mid-height; hemisphere: base centre.
  Vec3<S> geometric_centre() const noexcept {
    if (shape != ObstacleShape::cylinder) return position;
    return Vec3<S>(position.x(), position.y(), position.z() + height / S(2));
  }
  /// v_o of Eq. 18 [m/s].
  S speed() const noexcept { return velocity.norm(); }
};

/// The smallest axis-aligned box holding the solid (the broadphase's bounding volume): sphere
/// centre +- R; cylinder base disk +- R in x, y and [z, z + H]; hemisphere +- R in x, y and
/// [z, z + R] (the dome stands on its base).
template <class S>
Box3<S> bounding_box(const Obstacle<S>& o) noexcept {
  const Vec3<S> r(o.radius, o.radius, o.radius);
  switch (o.shape) {
    case ObstacleShape::cylinder:
      return {o.position - Vec3<S>(o.radius, o.radius, S(0)),
              o.position + Vec3<S>(o.radius, o.radius, o.height)};
    case ObstacleShape::hemisphere:
      return {o.position - Vec3<S>(o.radius, o.radius, S(0)), o.position + r};
    case ObstacleShape::sphere:
    default:
      return {o.position - r, o.position + r};
  }
}

/// Result of a surface query.
template <class S>
struct SurfacePoint {
  Vec3<S> point = Vec3<S>::Zero();    ///< x_op [m]
  Vec3<S> normal = Vec3<S>::UnitZ();  ///< unit outward surface normal at `point`
  S signed_distance = S(0);           ///< [m] > 0 outside, < 0 inside, 0 on the surface
};

namespace detail {

// Below far_length a squared coordinate difference (times 3) cannot overflow. Beyond it the
// queries rescale by the power of two far_scale, which is exact (see world_query).
template <class S>
constexpr S far_length() noexcept {
  return std::is_same_v<S, float> ? S(0x1p62) : S(0x1p510);
}
template <class S>
constexpr S far_scale() noexcept {
  return std::is_same_v<S, float> ? S(0x1p-66) : S(0x1p-514);
}

// The kernels below take obstacle-local coordinates q = p - position and the origin c (the
// position; zero in the far field) and return world coordinates c + local point. Why this shape:
// q arrives as three scalars in registers, not as a fresh stack object that a float kernel
// reloads with a straddling 8-byte load; and the result goes straight into the caller's return
// slot, never stored and re-read with other widths by a wrapper. Both patterns are failed
// store-forwards (docs/performance.md, "Design measurements", has the figures).

template <class S>
inline SurfacePoint<S> sphere_local(S x, S y, S z, S R, const Vec3<S>& c) noexcept {
  const Vec3<S> q(x, y, z);
  const S n = q.norm();
  // Within tiny_length of the centre every direction is nearest: fixed +z.
  const Vec3<S> u = n > tiny_length<S>() ? Vec3<S>(q / n) : Vec3<S>::UnitZ();
  return {c + R * u, u, n - R};
}

// Normal of a rim region: from the rim point towards p, (a along the radial unit u, b along z).
template <class S>
inline Vec3<S> rim_normal(S a, S b, S ux, S uy) noexcept {
  const S d = std::sqrt(a * a + b * b);
  if (!(d > S(0))) return Vec3<S>(ux, uy, S(0));  // a*a underflowed for an absurdly small radius
  return Vec3<S>(a * ux / d, a * uy / d, b / d);
}

// Cylinder with its base centre at c. Regions of the (rho, z) half-plane: side, caps, rims
// (outside) and the three nearest-feature zones inside.
template <class S>
inline SurfacePoint<S> cylinder_local(S x, S y, S z, S R, S H, const Vec3<S>& c) noexcept {
  const S r = std::sqrt(x * x + y * y);
  const bool on_axis = !(r > tiny_length<S>());
  const S ux = on_axis ? S(1) : x / r;  // on the axis the radial direction is fixed: +x
  const S uy = on_axis ? S(0) : y / r;
  const Vec3<S> side_normal(ux, uy, S(0));
  if (r > R) {
    if (z >= S(0) && z <= H) return {c + Vec3<S>(R * ux, R * uy, z), side_normal, r - R};
    const S zc = z > H ? H : S(0);  // top or bottom rim
    const S a = r - R;
    const S b = z - zc;
    return {c + Vec3<S>(R * ux, R * uy, zc), rim_normal(a, b, ux, uy), std::sqrt(a * a + b * b)};
  }
  if (z > H) return {c + Vec3<S>(x, y, H), Vec3<S>::UnitZ(), z - H};
  if (z < S(0)) return {c + Vec3<S>(x, y, S(0)), -Vec3<S>::UnitZ(), -z};
  // Inside: the nearest of side, top, bottom. Ties go to the top, then the side: a point is never
  // pushed out through the ground.
  const S side = R - r;
  const S top = H - z;
  const S bottom = z;
  if (top <= side && top <= bottom) return {c + Vec3<S>(x, y, H), Vec3<S>::UnitZ(), -top};
  if (side <= bottom) return {c + Vec3<S>(R * ux, R * uy, z), side_normal, -side};
  return {c + Vec3<S>(x, y, S(0)), -Vec3<S>::UnitZ(), -bottom};
}

// Hemisphere with its base centre at c: solid {|q| <= R, z >= 0}.
template <class S>
inline SurfacePoint<S> hemisphere_local(S x, S y, S z, S R, const Vec3<S>& c) noexcept {
  if (z < S(0)) {
    // Below the base plane the nearest point of the solid lies in the base disk: dropping any
    // point of the solid to z = 0 keeps it in the solid and brings it closer.
    const S r = std::sqrt(x * x + y * y);
    if (r <= R) return {c + Vec3<S>(x, y, S(0)), -Vec3<S>::UnitZ(), -z};
    const S ux = x / r;  // r > R > 0
    const S uy = y / r;
    const S a = r - R;
    return {c + Vec3<S>(R * ux, R * uy, S(0)), rim_normal(a, z, ux, uy), std::sqrt(a * a + z * z)};
  }
  const Vec3<S> q(x, y, z);
  const S n = q.norm();
  // Above the plane and outside the ball the ball's nearest point R q/|q| has z >= 0: the dome.
  if (n > R) return {c + R * Vec3<S>(q / n), Vec3<S>(q / n), n - R};
  // Inside: dome or base disk, ties to the dome (upward exit).
  const S dome = R - n;
  if (dome <= z) {
    const Vec3<S> u = n > tiny_length<S>() ? Vec3<S>(q / n) : Vec3<S>::UnitZ();
    return {c + R * u, u, -dome};
  }
  return {c + Vec3<S>(x, y, S(0)), -Vec3<S>::UnitZ(), -z};
}

// Centre line, cylinder (base centre at c): the ray from x_o = c + (0, 0, H/2) through p leaves
// the solid at x_o + s d, d = p - x_o, s = min(R / rho_d, (H/2) / |d_z|).
template <class S>
inline SurfacePoint<S> cylinder_centre_line_local(S x, S y, S z, S R, S H,
                                                  const Vec3<S>& c) noexcept {
  const S h = H / S(2);
  const Vec3<S> d(x, y, z - h);
  const S n = d.norm();
  if (!(n > tiny_length<S>())) {  // p at x_o: fixed direction +z, the top cap centre
    const Vec3<S> top(S(0), S(0), H);
    return {c + top, Vec3<S>::UnitZ(), -(top - Vec3<S>(x, y, z)).norm()};
  }
  const S rho = std::sqrt(d.x() * d.x() + d.y() * d.y());
  const S az = std::abs(d.z());
  if (h * rho <= R * az) {  // cap first (ties at the rim count as the cap); az > 0 here
    const S s = h / az;
    const bool up = d.z() > S(0);
    return {c + Vec3<S>(s * d.x(), s * d.y(), up ? H : S(0)),
            Vec3<S>(S(0), S(0), up ? S(1) : S(-1)), (S(1) - s) * n};
  }
  const S s = R / rho;  // rho > 0 here
  return {c + Vec3<S>(s * d.x(), s * d.y(), h + s * d.z()), Vec3<S>(d.x() / rho, d.y() / rho, S(0)),
          (S(1) - s) * n};
}

// Centre line, hemisphere: x_o is the base centre, itself on the surface. From p above the base
// plane the segment first meets the dome at R q/|q|; from p below it, it meets the solid only at
// x_o (normal -z). Inside, the ray from x_o through p leaves through the dome.
template <class S>
inline SurfacePoint<S> hemisphere_centre_line_local(S x, S y, S z, S R, const Vec3<S>& c) noexcept {
  const Vec3<S> q(x, y, z);
  const S n = q.norm();
  if (!(n > tiny_length<S>())) {  // p at x_o: fixed direction +z, the dome top
    const Vec3<S> top(S(0), S(0), R);
    return {c + top, Vec3<S>::UnitZ(), -(top - q).norm()};
  }
  if (z < S(0)) return {c, -Vec3<S>::UnitZ(), n};
  const Vec3<S> u = q / n;
  return {c + R * u, u, n - R};
}

enum class QueryKind { closest, centre_line };

template <class S>
inline SurfacePoint<S> local_query(QueryKind kind, ObstacleShape shape, S x, S y, S z, S R, S H,
                                   const Vec3<S>& c) noexcept {
  switch (shape) {
    case ObstacleShape::cylinder:
      return kind == QueryKind::closest ? cylinder_local(x, y, z, R, H, c)
                                        : cylinder_centre_line_local(x, y, z, R, H, c);
    case ObstacleShape::hemisphere:
      return kind == QueryKind::closest ? hemisphere_local(x, y, z, R, c)
                                        : hemisphere_centre_line_local(x, y, z, R, c);
    case ObstacleShape::sphere:
    default:  // validate() rejects other values; answer as a sphere to stay total
      return sphere_local(x, y, z, R, c);  // the centre line of a sphere is its closest point
  }
}

template <class S>
inline S extent(const Obstacle<S>& o) noexcept {
  return o.shape == ObstacleShape::cylinder && o.height > o.radius ? o.height : o.radius;
}

template <class S>
inline bool in_direct_range(const Obstacle<S>& o, S x, S y, S z) noexcept {
  const S far = far_length<S>();
  return std::abs(x) <= far && std::abs(y) <= far && std::abs(z) <= far && extent(o) <= far;
}

// Far field (|q| > 4.6e18 m in float, 3e153 m in double): squares would overflow. Scaling every
// length by a power of two is exact (up to underflow of negligible terms), so this is the same
// answer; only a signed distance beyond the largest finite value saturates. Rare: out of line.
template <class S>
SurfacePoint<S> far_query(QueryKind kind, const Obstacle<S>& o, const Vec3<S>& p, S H) noexcept {
  const S k = far_scale<S>();
  SurfacePoint<S> s =
      local_query(kind, o.shape, k * p.x() - k * o.position.x(), k * p.y() - k * o.position.y(),
                  k * p.z() - k * o.position.z(), k * o.radius, k * H, Vec3<S>::Zero().eval());
  s.point = o.position + s.point / k;
  const S big = std::numeric_limits<S>::max();
  const S d = s.signed_distance / k;
  s.signed_distance = d > big ? big : (d < -big ? -big : d);
  return s;
}

template <class S>
inline SurfacePoint<S> world_query(QueryKind kind, const Obstacle<S>& o,
                                   const Vec3<S>& p) noexcept {
  const S H = o.shape == ObstacleShape::cylinder ? o.height : S(0);
  const S x = p.x() - o.position.x();
  const S y = p.y() - o.position.y();
  const S z = p.z() - o.position.z();
  if (in_direct_range(o, x, y, z))
    return local_query(kind, o.shape, x, y, z, o.radius, H, o.position);
  return far_query(kind, o, p, H);
}

}  // namespace detail

/// Euclidean nearest surface point x_op, exact closed form. Fixed choices where the nearest point
/// is not unique: p at a sphere centre (or a hemisphere centre, dome nearest) -> normal +z; p on a
/// cylinder axis with the side nearest -> normal +x; inside ties -> top cap, then side, then
/// bottom (cylinder) and dome before base (hemisphere). For every p (inside too) p = point +
/// signed_distance * normal up to rounding, except at those fixed choices.
template <class S>
SurfacePoint<S> closest_surface_point(const Obstacle<S>& o, const Vec3<S>& p) noexcept {
  return detail::world_query(detail::QueryKind::closest, o, p);
}

/// Distance policy of a Controller (its second template parameter): how x_op of Eq. 16-19 is
/// found when SurfacePointRule::closest_point is chosen. Any type with this member works; this one
/// is the closed form above and needs Eigen only. FclDistance (iapf/fcl/distance.hpp) is FCL's.
struct ClosedFormDistance {
  template <class S>
  SurfacePoint<S> closest(const Obstacle<S>& o, const Vec3<S>& p) const noexcept {
    return closest_surface_point(o, p);
  }
};

/// The paper's literal x_op (text under Eq. 20): where the segment from p to x_o =
/// geometric_centre() meets the surface, the crossing nearest p. signed_distance = +-|p - point|,
/// normal = outward surface normal at point (at a cylinder rim: the cap's; at a hemisphere rim:
/// the dome's). It is never shorter than the closest-point distance. Extensions, documented:
///   p inside: the segment lies in the solid; the point is where the ray from x_o through p
///     leaves it (signed_distance < 0);
///   p within tiny_length of x_o: fixed direction +z (sphere/hemisphere top, cylinder top cap);
///   hemisphere, p below the base plane: x_o is itself on the base disk, so the point is x_o with
///     normal -z (a discontinuity at the base plane, inherent to the definition).
template <class S>
SurfacePoint<S> centre_line_surface_point(const Obstacle<S>& o, const Vec3<S>& p) noexcept {
  return detail::world_query(detail::QueryKind::centre_line, o, p);
}

/// A static or moving obstacle over time (the paper's moving sphere "moves from (120,25,95) to
/// (25,120,95) at v_o = 5 m/s"). Moving: straight line from body.position to end at constant
/// `speed`, reached at T = |end - start| / speed; for t >= T it rests at end with zero velocity.
/// Static: body.position for all t, zero velocity. body.velocity is ignored (at() sets it).
template <class S>
struct ObstacleTrack {
  Obstacle<S> body;  ///< shape and size; body.position is the start position
  bool moving = false;
  Vec3<S> end = Vec3<S>::Zero();  ///< [m] final position (moving only)
  S speed = S(0);                 ///< [m/s] > 0 when moving

  /// The obstacle at time t [s] with position and velocity filled in. t < 0 (and NaN) count as 0.
  Obstacle<S> at(S t) const noexcept {
    Obstacle<S> o = body;
    o.velocity.setZero();
    if (!moving) return o;
    const Vec3<S> delta = end - body.position;
    const S length = delta.norm();
    const S duration = length / speed;
    const S tc = t > S(0) ? t : S(0);
    if (!(tc < duration)) {  // arrived (also a zero-length path)
      o.position = end;
      return o;
    }
    o.position = body.position + delta * (tc / duration);
    o.velocity = delta * (speed / length);
    return o;
  }
};

/// The one obstacle check (the YAML loader, Scenario validation and the API all use it): every
/// problem of the track, each with its key path under `prefix` (e.g. "obstacles[3].radius").
/// height is checked only for a cylinder, motion only for a moving track; body.velocity is
/// ignored (at() sets it). Set-up only: it builds strings.
template <class S>
void validate(const ObstacleTrack<S>& tr, const std::string& prefix, ConfigIssues& out) {
  detail::IssueCollector c(out);
  const Obstacle<S>& o = tr.body;
  if (o.shape != ObstacleShape::sphere && o.shape != ObstacleShape::cylinder &&
      o.shape != ObstacleShape::hemisphere)
    c.add(prefix + ".shape", "must be sphere, cylinder or hemisphere");
  c.finite_vector(prefix + ".position", o.position);
  c.positive(prefix + ".radius", o.radius);
  if (o.shape == ObstacleShape::cylinder) c.positive(prefix + ".height", o.height);
  if (!tr.moving) return;
  c.finite_vector(prefix + ".motion.to", tr.end);
  c.positive(prefix + ".motion.speed", tr.speed);
}

template <class S>
ConfigIssues validate(const ObstacleTrack<S>& tr, const std::string& prefix = "obstacle") {
  ConfigIssues out;
  validate(tr, prefix, out);
  return out;
}

/// The same for one sensed obstacle at one instant (velocity must be finite too).
template <class S>
ConfigIssues validate(const Obstacle<S>& o, const std::string& prefix = "obstacle") {
  ConfigIssues out;
  validate(ObstacleTrack<S>{o, false, Vec3<S>::Zero(), S(0)}, prefix, out);
  detail::IssueCollector(out).finite_vector(prefix + ".velocity", o.velocity);
  return out;
}

}  // namespace iapf
