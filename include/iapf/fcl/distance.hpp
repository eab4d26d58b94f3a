// iapf::fcl: the FCL distance backend. The same surface query as closest_surface_point()
// (iapf/obstacles.hpp) through FCL's narrowphase, and FclDistance, the policy that makes a
// Controller use it: `iapf::Controller<S, iapf::FclDistance>`. Needs FCL (and its libccd); nothing
// in the core includes this header.
#pragma once

#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_cylinder.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_sphere.h>

#include "iapf/obstacles.hpp"
#include "iapf/types.hpp"

namespace iapf {
namespace detail {

// FCL's probe: a sphere of radius 0 at p. FCL's sphere-sphere and sphere-cylinder distance
// routines are closed forms (no GJK iteration), exact to rounding for radius 0, and they only
// touch fixed-size Eigen values on the stack. Returns false when FCL does not prove separation
// (p inside or on the surface): FCL gives no signed distance there.
template <class S>
inline fcl::Transform3<S> translation(const Vec3<S>& t) noexcept {
  fcl::Transform3<S> X = fcl::Transform3<S>::Identity();
  X.translation() = t;
  return X;
}

template <class S>
inline bool fcl_sphere_distance(const Vec3<S>& p, const Vec3<S>& centre, S R, Vec3<S>* point,
                                S* distance) noexcept {
  const fcl::Sphere<S> probe(S(0));
  const fcl::Sphere<S> ball(R);
  return fcl::detail::sphereSphereDistance(probe, translation(p), ball, translation(centre),
                                           distance, static_cast<Vec3<S>*>(nullptr), point);
}

// fcl::Cylinder is centred on its origin with axis z: pass the mid-axis point.
template <class S>
inline bool fcl_cylinder_distance(const Vec3<S>& p, const Vec3<S>& mid_axis, S R, S H,
                                  Vec3<S>* point, S* distance) noexcept {
  const fcl::Sphere<S> probe(S(0));
  const fcl::Cylinder<S> cylinder(R, H);
  return fcl::detail::sphereCylinderDistance(probe, translation(p), cylinder, translation(mid_axis),
                                             distance, static_cast<Vec3<S>*>(nullptr), point);
}

}  // namespace detail

/// The same query through FCL 0.7's narrowphase: a radius-0 fcl::Sphere at p against
///   sphere:     fcl::Sphere(R), fcl::detail::sphereSphereDistance;
///   cylinder:   fcl::Cylinder(R, H) at the mid-axis point, fcl::detail::sphereCylinderDistance;
///   hemisphere: FCL has no hemisphere. Above the base plane (z >= base) the hemisphere's nearest
///               point is the full sphere's (see hemisphere_local), so FCL's sphere query is
///               exact there; below it the nearest point lies in the base disk, which is also
///               the nearest point of any cylinder of radius R standing on that disk, so FCL's
///               cylinder query with fcl::Cylinder(R, R) on the base is exact there. No hull.
/// These are the routines GJKSolver_libccd dispatches sphere-sphere and sphere-cylinder to;
/// calling them directly skips the solver object. Where FCL proves no separation (inside, on the
/// surface) or the distance is below tiny_length (normal ill-defined), and in the far field, the
/// closed form answers. normal = (p - point) / |p - point|; its direction error is about
/// eps |p| / distance, worse than the closed form's per-feature normals close to the surface.
/// Allocation: none. Checked (FCL 0.7.0, GCC 12, -O2) with a counting global operator new over
/// 3e5 queries per shape and scalar, and with valgrind's heap count (same total for 1 and 2e4
/// query rounds): 0 per query, float and double, every shape and region. The fcl::Sphere /
/// fcl::Cylinder temporaries are stack objects (vtable, AABB); the routines touch no std::vector.
/// Slower than the closed form: the double routines are out-of-line in libfcl and do a full
/// rigid-transform inverse and product (figures: docs/performance.md).
template <class S>
SurfacePoint<S> closest_surface_point_fcl(const Obstacle<S>& o, const Vec3<S>& p) noexcept {
  if (!detail::in_direct_range(o, p.x() - o.position.x(), p.y() - o.position.y(),
                               p.z() - o.position.z()))
    return closest_surface_point(o, p);
  Vec3<S> point = Vec3<S>::Zero();
  S distance = S(-1);
  bool outside = false;
  switch (o.shape) {
    case ObstacleShape::cylinder:
      outside = detail::fcl_cylinder_distance(p, o.geometric_centre(), o.radius, o.height, &point,
                                              &distance);
      break;
    case ObstacleShape::hemisphere:
      if (p.z() < o.position.z()) {
        const Vec3<S> mid(o.position.x(), o.position.y(), o.position.z() + o.radius / S(2));
        outside = detail::fcl_cylinder_distance(p, mid, o.radius, o.radius, &point, &distance);
      } else {
        outside = detail::fcl_sphere_distance(p, o.position, o.radius, &point, &distance);
      }
      break;
    case ObstacleShape::sphere:
    default:
      outside = detail::fcl_sphere_distance(p, o.position, o.radius, &point, &distance);
      break;
  }
  const Vec3<S> v = p - point;
  const S len = v.norm();
  if (!outside || !(len > detail::tiny_length<S>())) return closest_surface_point(o, p);
  return {point, detail::unit_or_zero(v, len), distance};
}

/// Distance policy (see ClosedFormDistance in iapf/obstacles.hpp): x_op through FCL.
struct FclDistance {
  template <class S>
  SurfacePoint<S> closest(const Obstacle<S>& o, const Vec3<S>& p) const noexcept {
    return closest_surface_point_fcl(o, p);
  }
};

/// The backends a scenario can choose at run time (YAML `controller.distance_backend`).
enum class DistanceBackend { closed_form, fcl };

inline const char* to_string(DistanceBackend b) noexcept {
  return b == DistanceBackend::fcl ? "fcl" : "closed_form";
}

/// Distance policy chosen at run time, for the simulator: one Controller type whatever the
/// scenario asks for. Both backends are exact (see closest_surface_point_fcl).
struct SelectableDistance {
  DistanceBackend backend = DistanceBackend::closed_form;
  template <class S>
  SurfacePoint<S> closest(const Obstacle<S>& o, const Vec3<S>& p) const noexcept {
    return backend == DistanceBackend::fcl ? closest_surface_point_fcl(o, p)
                                           : closest_surface_point(o, p);
  }
};

}  // namespace iapf
