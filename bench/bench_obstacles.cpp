// One distance query, per shape: the closed form (double, float), the same query through FCL's
// narrowphase routines (closest_surface_point_fcl), and plain FCL the way a naive user calls it:
// fcl::distance on two fcl::CollisionObjects, a 1 mm probe sphere moved to the query point.
//
// Query points: 1024 seeded random points outside the obstacle, 0.5 m to 20 m (d_omax of the
// diamond) from its surface, i.e. where the repulsive branch of the controller runs. Each
// iteration is one query on the next point. Obstacles are the diamond's Table 1 shapes.
#include <benchmark/benchmark.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <array>
#include <iapf/fcl/distance.hpp>
#include <iapf/obstacles.hpp>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace {

using iapf::Obstacle;
using iapf::ObstacleShape;
using iapf::Vec3;

constexpr std::size_t kPoints = 1024;  // power of two: index with a mask

template <class S>
Obstacle<S> table1_obstacle(ObstacleShape shape) {
  Obstacle<S> o;
  o.shape = shape;
  switch (shape) {
    case ObstacleShape::sphere:
      o.position = Vec3<S>(135, 365, 95);
      o.radius = 20;
      break;
    case ObstacleShape::cylinder:
      o.position = Vec3<S>(50, 382, 0);
      o.radius = 15;
      o.height = 200;
      break;
    case ObstacleShape::hemisphere:
      o.position = Vec3<S>(350, 50, 0);
      o.radius = 40;
      break;
  }
  return o;
}


/// Seeded points 0.5 m to 20 m outside the surface (rejection sampling in double, then cast).
template <class S>
std::vector<Vec3<S>> query_points(ObstacleShape shape) {
  const Obstacle<double> o = table1_obstacle<double>(shape);
  const double R = o.radius;
  const double H = shape == ObstacleShape::cylinder ? o.height : R;
  auto g = iapf_bench::rng(static_cast<std::uint64_t>(shape));
  std::uniform_real_distribution<double> uxy(-R - 20, R + 20), uz(-20, H + 20);
  std::vector<Vec3<S>> pts;
  while (pts.size() < kPoints) {
    const Vec3<double> p = o.position + Vec3<double>(uxy(g), uxy(g), uz(g));
    const double d = iapf::closest_surface_point(o, p).signed_distance;
    if (d > 0.5 && d <= 20.0) pts.push_back(p.cast<S>());
  }
  return pts;
}

template <class S>
void closed_form(benchmark::State& state, ObstacleShape shape) {
  const Obstacle<S> o = table1_obstacle<S>(shape);
  const std::vector<Vec3<S>> pts = query_points<S>(shape);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = iapf::closest_surface_point(o, pts[i++ & (kPoints - 1)]);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

template <class S>
void via_fcl_routines(benchmark::State& state, ObstacleShape shape) {
  const Obstacle<S> o = table1_obstacle<S>(shape);
  const std::vector<Vec3<S>> pts = query_points<S>(shape);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = iapf::closest_surface_point_fcl(o, pts[i++ & (kPoints - 1)]);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

/// The naive FCL user: CollisionObjects built once, the probe moved with setTranslation +
/// computeAABB, fcl::distance with nearest points (the controller needs x_op). FCL has no
/// hemisphere: above its base the full sphere answers, below it a cylinder (R, R) on the base
/// disk (the same split as closest_surface_point_fcl, see obstacles.hpp).
void plain_fcl(benchmark::State& state, ObstacleShape shape) {
  using S = double;
  const Obstacle<S> o = table1_obstacle<S>(shape);
  const std::vector<Vec3<S>> pts = query_points<S>(shape);
  const auto at = [](const Vec3<S>& t) {
    fcl::Transform3<S> X = fcl::Transform3<S>::Identity();
    X.translation() = t;
    return X;
  };
  fcl::CollisionObject<S> probe(std::make_shared<fcl::Sphere<S>>(1e-3));
  std::unique_ptr<fcl::CollisionObject<S>> upper, lower;  // lower: hemisphere below its base only
  switch (shape) {
    case ObstacleShape::sphere:
      upper = std::make_unique<fcl::CollisionObject<S>>(std::make_shared<fcl::Sphere<S>>(o.radius),
                                                        at(o.position));
      break;
    case ObstacleShape::cylinder:
      upper = std::make_unique<fcl::CollisionObject<S>>(
          std::make_shared<fcl::Cylinder<S>>(o.radius, o.height), at(o.geometric_centre()));
      break;
    case ObstacleShape::hemisphere:
      upper = std::make_unique<fcl::CollisionObject<S>>(std::make_shared<fcl::Sphere<S>>(o.radius),
                                                        at(o.position));
      lower = std::make_unique<fcl::CollisionObject<S>>(
          std::make_shared<fcl::Cylinder<S>>(o.radius, o.radius),
          at(o.position + Vec3<S>(0, 0, o.radius / 2)));
      break;
  }
  fcl::DistanceRequest<S> request;
  request.enable_nearest_points = true;
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3<S>& p = pts[i++ & (kPoints - 1)];
    probe.setTranslation(p);
    probe.computeAABB();
    const fcl::CollisionObject<S>* other =
        lower && p.z() < o.position.z() ? lower.get() : upper.get();
    fcl::DistanceResult<S> result;
    fcl::distance(&probe, other, request, result);
    benchmark::DoNotOptimize(result.min_distance);
    benchmark::DoNotOptimize(result.nearest_points[1]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

const bool registered = [] {
  for (ObstacleShape s :
       {ObstacleShape::sphere, ObstacleShape::cylinder, ObstacleShape::hemisphere}) {
    const std::string n = iapf::to_string(s);
    benchmark::RegisterBenchmark(("distance/closed_form/double/" + n).c_str(), closed_form<double>,
                                 s);
    benchmark::RegisterBenchmark(("distance/closed_form/float/" + n).c_str(), closed_form<float>,
                                 s);
    benchmark::RegisterBenchmark(("distance/fcl_routines/double/" + n).c_str(),
                                 via_fcl_routines<double>, s);
    benchmark::RegisterBenchmark(("distance/plain_fcl/double/" + n).c_str(), plain_fcl, s);
  }
  return true;
}();

}  // namespace
