// The obstacle broadphase's column grid of boxes: exact range queries, each box once, also with
// boxes spanning many columns, tall boxes, empty boxes and far outliers.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iapf/all.hpp>
#include <random>
#include <vector>

using namespace iapf;

TEST_CASE("a box-grid range query returns exactly the boxes within the radius, each once",
          "[broadphase]") {
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-300, 300);
  std::vector<Obstacle<double>> obs(500);
  for (std::size_t o = 0; o < obs.size(); ++o) {
    obs[o].shape = static_cast<ObstacleShape>(o % 3);
    obs[o].position = {u(g), u(g), u(g)};
    obs[o].radius = 1 + std::abs(u(g)) / 20;
    obs[o].height = std::abs(u(g)) * 3;  // some very tall cylinders
  }
  obs[7].radius = 250;                // spans far more than kMaxColumns columns
  obs[11].position = {1e6, -2e6, 0};  // a far outlier stretches the grid
  for (double cell : {5.0, 40.0, 400.0}) {
    BoxGrid<double> grid;
    grid.reserve(obs.size());
    grid.build(
        obs.size(),
        [&](std::size_t o) { return o % 5 == 0 ? Box3<double>() : bounding_box(obs[o]); }, cell);
    for (int q = 0; q < 400; ++q) {
      const Vec3<double> p(u(g), u(g), u(g));
      const double r = q % 50 == 0 ? 5e6 : std::abs(u(g)) / 5;
      std::vector<std::size_t> got, want;
      grid.for_each_within(p, r, [&](std::size_t o) { got.push_back(o); });
      for (std::size_t o = 0; o < obs.size(); ++o)
        if (o % 5 != 0 && bounding_box(obs[o]).squared_distance(p) <= r * r) want.push_back(o);
      std::sort(got.begin(), got.end());
      INFO("cell " << cell << ", query " << q);
      CHECK(std::adjacent_find(got.begin(), got.end()) == got.end());  // each box once
      CHECK(got == want);
    }
  }
}

TEST_CASE("the grid's spatial order lists every UAV once, non-finite ones last", "[broadphase]") {
  std::mt19937_64 g(10);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<Vec3<double>> pts(300);
  for (auto& p : pts) p = {u(g), u(g), u(g)};
  pts[17].y() = std::numeric_limits<double>::infinity();
  pts[200].z() = std::numeric_limits<double>::quiet_NaN();
  PointGrid<double> grid;
  grid.reserve(pts.size());
  grid.build(
      pts.size(), [&](std::size_t i) -> const Vec3<double>& { return pts[i]; }, 30);
  const std::vector<std::uint32_t>& order = grid.order();
  REQUIRE(order.size() == pts.size());
  CHECK(order[order.size() - 2] == 17);
  CHECK(order.back() == 200);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) CHECK(sorted[i] == i);
  CHECK(grid.size() == pts.size() - 2);
}

TEST_CASE("with the metrics off, the per-UAV clearance search equals the all-pairs statistics",
          "[broadphase][simulator]") {
  // A crowded world with moving obstacles and UAVs that graze them.
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> u(0, 250);
  Scenario<double> sc;
  sc.controller.repulsive.d_min = 2;
  sc.controller.repulsive.d_max = 20;
  sc.controller.inter_uav.d_max = 60;
  sc.controller.velocity_damping = 0.5;
  sc.controller.scales.length_unit = 10;
  sc.dt = 0.05;
  sc.duration = 1e6;
  sc.stop.when_all_arrived = false;
  sc.metrics.enabled = false;
  for (int o = 0; o < 80; ++o) {
    ObstacleTrack<double> t;
    t.body.shape = static_cast<ObstacleShape>(o % 3);
    t.body.radius = 3 + o % 7;
    t.body.height = 120;
    t.body.position = {u(g), u(g), o % 3 == 0 ? u(g) : 0.0};
    if (o % 4 == 0) {
      t.moving = true;
      t.end = t.body.position + Vec3<double>(50, 30, 0);
      t.speed = 7;
    }
    sc.obstacles.push_back(t);
  }
  while (sc.uavs.size() < 120) {
    UavSpec<double> s;
    s.start.position = {u(g), u(g), 5 + u(g)};
    s.target = s.start.position + Vec3<double>(100, -60, 0);
    bool ok = true;
    for (const auto& other : sc.uavs)
      ok = ok && (other.start.position - s.start.position).norm() > 3;
    for (const auto& t : sc.obstacles)
      ok = ok && closest_surface_point(t.at(0), s.start.position).signed_distance > 3 &&
           (t.moving || closest_surface_point(t.body, s.target).signed_distance > 3);
    s.formation_offset = s.start.position;  // d_uij = the start distances
    if (ok) sc.uavs.push_back(s);
  }
  const std::size_t n = sc.uavs.size();
  for (std::size_t i = 0; i + 1 < n; ++i) sc.edges.push_back({i, i + 1, 1.0, std::nullopt});
  Simulator<double> reference(sc, {1, false});
  Simulator<double> culled(sc, {2, true});
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 150; ++k) {
    const Clearance<double>& a = reference.proximity().clearance;
    const Clearance<double>& b = culled.proximity().clearance;
    INFO("step " << k);
    REQUIRE(a.distance == b.distance);
    REQUIRE(a.uav == b.uav);
    REQUIRE(a.obstacle == b.obstacle);
    REQUIRE(reference.proximity().separation.distance == culled.proximity().separation.distance);
    closest = std::min(closest, a.distance);
    reference.step();
    culled.step();
  }
  CHECK(closest < 20);  // the search was exercised near obstacles, not only far from them
  CHECK(reference.statistics().min_clearance_seen().distance ==
        culled.statistics().min_clearance_seen().distance);
  CHECK(reference.statistics().min_clearance_seen().uav ==
        culled.statistics().min_clearance_seen().uav);
  CHECK(reference.statistics().min_clearance_time() == culled.statistics().min_clearance_time());
}

TEST_CASE("nearest_obstacle is exact: box corners that are close do not hide a nearer surface",
          "[broadphase]") {
  // Big hemispheres and tall cylinders: their boxes reach far closer to a point than their
  // surfaces, so a first candidate is often not the nearest.
  std::mt19937_64 g(14);
  std::uniform_real_distribution<double> u(-400, 400);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Obstacle<double>> obs(40 + trial);
    for (std::size_t o = 0; o < obs.size(); ++o) {
      obs[o].shape = static_cast<ObstacleShape>(o % 3);
      obs[o].radius = o % 3 == 0 ? 2.0 : 20 + std::abs(u(g)) / 8;
      obs[o].height = 300;
      obs[o].position = {u(g), u(g), o % 3 == 0 ? u(g) / 2 : 0.0};
    }
    const Span<const Obstacle<double>> ob(obs.data(), obs.size());
    Broadphase<double> bp;
    bp.reset(0, ob, std::vector<char>(obs.size(), 0), 10 + 10 * (trial % 4));
    std::vector<std::uint32_t> scratch;
    for (int q = 0; q < 200; ++q) {
      const Vec3<double> p(u(g), u(g), std::abs(u(g)) / 2);
      Nearest<double> want;
      for (std::size_t o = 0; o < obs.size(); ++o) {
        const double d = closest_surface_point(obs[o], p).signed_distance;
        if (want.improved_by(d, static_cast<int>(o))) want = {d, static_cast<int>(o)};
      }
      const double hint = q % 2 == 0 ? 0.0 : 1.0;  // no hint, or a hint far too small
      const Nearest<double> got = bp.nearest_obstacle(p, ob, hint, scratch);
      INFO("trial " << trial << ", query " << q);
      CHECK(got.index == want.index);
      CHECK(got.distance == want.distance);
    }
  }
}
