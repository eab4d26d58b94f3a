// Tests include/iapf/sim/spatial_grid.hpp.
// The UAVs' point grid: box queries visit exactly the points in the box, each once; its spatial
// order lists every UAV once.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "iapf/box.hpp"
#include "iapf/sim/spatial_grid.hpp"
#include "support/same_bits.hpp"

using namespace iapf;
using namespace iapf_test;

TEST_CASE("a grid box query visits exactly the points in the box, each once", "[broadphase]") {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-500, 500);
  std::vector<Vec3<double>> pts(700);
  for (auto& p : pts) p = {u(g), u(g), u(g) / 10};
  pts[3] = {1e12, 0, 0};  // a huge spread forces coarser cells
  PointGrid<double> grid;
  grid.reserve(pts.size());
  for (double cell : {7.0, 60.0, 2000.0}) {
    grid.build(
        pts.size(), [&](std::size_t i) -> const Vec3<double>& { return pts[i]; }, cell);
    for (int q = 0; q < 200; ++q) {
      const Vec3<double> c(u(g), u(g), u(g) / 10);
      const double r = q % 10 == 0 ? 2e12 : std::abs(u(g)) / 4;
      const Box3<double> box = Box3<double>::around(c, r);
      std::vector<std::size_t> got, want;
      grid.for_each_in_box(box, [&](std::size_t i, const Vec3<double>& p) {
        CHECK(same_bits(p, pts[i]));
        if ((box.lo.array() <= p.array()).all() && (p.array() <= box.hi.array()).all())
          got.push_back(i);
      });
      for (std::size_t i = 0; i < pts.size(); ++i)
        if ((box.lo.array() <= pts[i].array()).all() && (pts[i].array() <= box.hi.array()).all())
          want.push_back(i);
      std::vector<std::size_t> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());  // no duplicates
      CHECK(sorted == want);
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
