// Tests include/iapf/sim/broadphase.hpp.
// The nearest-obstacle query is exact where the boxes mislead. (Its grids:
// test_box_grid.cpp, test_spatial_grid.cpp; its nearest-UAV queries: test_proximity.cpp.)
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "iapf/sim/broadphase.hpp"

using namespace iapf;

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
