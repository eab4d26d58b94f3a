// Tests include/iapf/sim/box_grid.hpp.
// The obstacle broadphase's column grid of boxes: exact range queries, each box once, also with
// boxes spanning many columns, tall boxes, empty boxes and far outliers.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "iapf/obstacles.hpp"
#include "iapf/sim/box_grid.hpp"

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
