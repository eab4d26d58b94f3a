// The swarm benchmark's world (iapf_swarm_bench, docs/performance.md, issue 12): N UAVs
// and M obstacles as an iapf::Scenario, plus the statistics that say what each UAV's control step
// sees in it (UAVs sensed, how many of them are linked, obstacles in range).
//
// Why this world and not bench_simulator.cpp's:
//  * UAV density is fixed by N alone: one UAV per cell^3 (cell = 50 m by default). The UAVs fly
//    in an altitude band of height H = 200 m (z from 10 to 210 m) over a square of side
//    S = sqrt(N cell^3 / H), as a swarm over terrain does; --band 0 makes it a cube of side
//    S = H = cell * cbrt(N) instead. Growing M only adds obstacles, into the same box, so obstacle
//    density is M / (S^2 H) = (M / N) per cell^3. (bench_simulator.cpp gave every body, UAV or
//    obstacle, a cell: adding obstacles thinned the UAVs out, so "growth with M" halved the UAVs
//    each one senses while it added obstacles.)
//  * What each UAV sees does not depend on N at fixed M / N: a band of fixed height keeps the
//    ground obstacles' share of the volume fixed. In a cube the towers (cylinders through the
//    whole height) cover a ground fraction that grows like N^(1/3) at fixed M / N (~60 % of the
//    ground at N = M = 10^4, ~86 % at 10^5 with the 5 m clearance): the obstacles within d_omax
//    double from 4.8 to 10.2 per UAV. For the same reason a target that is not clear is moved
//    (see below) instead of rejecting its start: targets 200 m along +x beyond the obstacle
//    field are always clear, so rejecting made starts pile up near that edge (in a cube at
//    N = M = 10^5: 62 UAVs sensed, 34 with moved targets).
//  * The graph is formation-like: each UAV linked to its k nearest UAVs at the start (k = 4,
//    the undirected union of those links), like a formation whose links join nearby members. The
//    ring over random ids (i +- 1, i +- 2) linked UAVs that are almost never within sensing range
//    of each other (0.007 of the sensed UAVs in issue 12's measurement, 0.0004 in this world at
//    N = M = 10^4), so the consensus term ran on far-away data and the inter-UAV field almost
//    never saw a linked pair. --graph ring keeps it, for comparison.
//  * Generation uses bench-local buckets, not the library's grids (spatial_grid.hpp,
//    box_grid.hpp), so the benchmark keeps compiling while the broadphase is rewritten.
//
// Kept from bench_simulator.cpp (it is fast and its world is valid): the obstacle mix (cycling
// sphere R 5 m anywhere in the band, vertical cylinder R 5 m from the ground to 10 m above the
// band, hemisphere R 10 m on the ground; every 24th obstacle a sphere moving at 5 m/s towards
// (-100, +100, 0) m), starts uniform in the band and >= 6 m apart, targets 200 m along +x (moved
// by up to 25 m in y and z, seeded, when that point is not clear), start and target >= 5 m from
// every obstacle surface (at t = 0), the diamond's controller (A4) and dynamics (dt 0.05 s,
// v_max 10 m/s), sensing range = d_umax = 100 m, d_omax = 20 m, links a_ij = 2 with d_uij = the
// start distance (from the formation offsets = start - centroid).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iapf/sim/scenario.hpp>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"

namespace iapf_bench {

enum class SwarmGraph { knn, ring };

struct SwarmWorldOptions {
  std::size_t n = 1000;
  std::size_t m = 0;
  std::uint64_t seed = 1;
  double cell = 50;   ///< [m] one UAV per cell^3
  double band = 200;  ///< [m] height of the UAVs' altitude band; 0: a cube
  std::size_t k = 4;  ///< links to the k nearest UAVs (SwarmGraph::knn)
  SwarmGraph graph = SwarmGraph::knn;
  bool metrics = true;  ///< Scenario::metrics.enabled (the CLI's default: on)
};

/// What the world looks like from each UAV at t = 0 (averages over the UAVs).
struct SwarmWorldStats {
  double side = 0;                ///< S [m], the side of the square the UAVs fly over
  double height = 0;              ///< H [m], the band's height (= S for a cube)
  double obstacles_per_cell3 = 0; ///< M / N: obstacles per cell^3
  double sensed = 0;              ///< UAVs within the sensing range (the controller's sensed set)
  double linked = 0;              ///< links (graph degree)
  double linked_sensed = 0;       ///< linked UAVs within the sensing range
  double link_fraction = 0;       ///< sum(linked_sensed) / sum(sensed): sensed UAVs that are linked
  double obstacles_in_range = 0;  ///< obstacles with signed distance <= d_omax
  std::size_t edges = 0;          ///< undirected links
  std::size_t components = 0;     ///< of the k-nearest graph before bridging
  std::size_t bridges = 0;        ///< links added to join them (validate() needs a spanning tree)
  std::size_t moving = 0;         ///< moving obstacles
  std::size_t start_attempts = 0; ///< random draws needed to place the N starts
  std::size_t moved_targets = 0;  ///< targets moved off start + 200 m x to a clear point
};

namespace detail {

/// Points in uniform cubic buckets (dynamic insertion): a bucket per cell, positions clamped
/// into the bucket range so that a query over [p - r, p + r] finds every point within r.
template <class S>
class PointBuckets {
 public:
  PointBuckets(const iapf::Vec3<S>& lo, const iapf::Vec3<S>& hi, S cell) : lo_(lo), cell_(cell) {
    for (int a = 0; a < 3; ++a)
      dim_[a] = std::max<long>(1, static_cast<long>(std::ceil((hi[a] - lo[a]) / cell)));
    buckets_.resize(static_cast<std::size_t>(dim_[0] * dim_[1] * dim_[2]));
  }
  void insert(std::uint32_t id, const iapf::Vec3<S>& p) {
    buckets_[index(cell_of(p))].push_back(id);
  }
  /// f(id) for every id in the buckets overlapping the cube [p - r, p + r] (a superset).
  template <class F>
  void for_each_near(const iapf::Vec3<S>& p, S r, F&& f) const {
    const auto a = cell_of(p - iapf::Vec3<S>::Constant(r));
    const auto b = cell_of(p + iapf::Vec3<S>::Constant(r));
    for (long x = a[0]; x <= b[0]; ++x)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long z = a[2]; z <= b[2]; ++z)
          for (std::uint32_t id : buckets_[index({x, y, z})]) f(id);
  }

 private:
  std::array<long, 3> cell_of(const iapf::Vec3<S>& p) const {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const S t = std::floor((p[a] - lo_[a]) / cell_);
      c[a] = t < 0 ? 0 : (t >= static_cast<S>(dim_[a]) ? dim_[a] - 1 : static_cast<long>(t));
    }
    return c;
  }
  std::size_t index(const std::array<long, 3>& c) const {
    return static_cast<std::size_t>((c[2] * dim_[1] + c[1]) * dim_[0] + c[0]);
  }
  iapf::Vec3<S> lo_;
  S cell_;
  long dim_[3] = {1, 1, 1};
  std::vector<std::vector<std::uint32_t>> buckets_;
};

/// Obstacles in xy columns: each listed in every column its xy extent (both ends of a moving
/// sphere's path included) overlaps. Queries deduplicate with a stamp (single-threaded).
template <class S>
class ObstacleColumns {
 public:
  ObstacleColumns(const std::vector<iapf::ObstacleTrack<S>>& obstacles, S column)
      : col_(column) {
    lo_[0] = lo_[1] = std::numeric_limits<S>::max();
    S hi[2] = {std::numeric_limits<S>::lowest(), std::numeric_limits<S>::lowest()};
    extents_.reserve(obstacles.size());
    for (const auto& t : obstacles) {
      std::array<S, 4> e{t.body.position.x() - t.body.radius, t.body.position.y() - t.body.radius,
                         t.body.position.x() + t.body.radius, t.body.position.y() + t.body.radius};
      if (t.moving) {
        e[0] = std::min(e[0], t.end.x() - t.body.radius);
        e[1] = std::min(e[1], t.end.y() - t.body.radius);
        e[2] = std::max(e[2], t.end.x() + t.body.radius);
        e[3] = std::max(e[3], t.end.y() + t.body.radius);
      }
      extents_.push_back(e);
      for (int a = 0; a < 2; ++a) {
        lo_[a] = std::min(lo_[a], e[a]);
        hi[a] = std::max(hi[a], e[a + 2]);
      }
    }
    if (obstacles.empty()) lo_[0] = lo_[1] = hi[0] = hi[1] = 0;
    for (int a = 0; a < 2; ++a)
      dim_[a] = std::max<long>(1, static_cast<long>(std::ceil((hi[a] - lo_[a]) / col_)));
    cols_.resize(static_cast<std::size_t>(dim_[0] * dim_[1]));
    for (std::size_t o = 0; o < extents_.size(); ++o) {
      const auto& e = extents_[o];
      for (long x = col_of(e[0], 0); x <= col_of(e[2], 0); ++x)
        for (long y = col_of(e[1], 1); y <= col_of(e[3], 1); ++y)
          cols_[static_cast<std::size_t>(y * dim_[0] + x)].push_back(static_cast<std::uint32_t>(o));
    }
    stamp_.assign(obstacles.size(), 0);
  }
  /// f(o) once for every obstacle whose xy extent comes within r of p's xy (a superset of the
  /// obstacles within r of p).
  template <class F>
  void for_each_near(const iapf::Vec3<S>& p, S r, F&& f) {
    if (stamp_.empty()) return;
    ++now_;
    for (long x = col_of(p.x() - r, 0); x <= col_of(p.x() + r, 0); ++x)
      for (long y = col_of(p.y() - r, 1); y <= col_of(p.y() + r, 1); ++y)
        for (std::uint32_t o : cols_[static_cast<std::size_t>(y * dim_[0] + x)]) {
          if (stamp_[o] == now_) continue;
          stamp_[o] = now_;
          const auto& e = extents_[o];
          if (p.x() + r < e[0] || p.x() - r > e[2] || p.y() + r < e[1] || p.y() - r > e[3])
            continue;
          f(o);
        }
  }

 private:
  long col_of(S v, int a) const {
    const S t = std::floor((v - lo_[a]) / col_);
    return t < 0 ? 0 : (t >= static_cast<S>(dim_[a]) ? dim_[a] - 1 : static_cast<long>(t));
  }
  S col_;
  S lo_[2] = {0, 0};
  long dim_[2] = {1, 1};
  std::vector<std::array<S, 4>> extents_;
  std::vector<std::vector<std::uint32_t>> cols_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t now_ = 0;
};

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace detail

/// The world of SwarmWorldOptions and its statistics. Throws std::runtime_error when the starts
/// cannot be placed (obstacles too dense for the 5 m clearance).
template <class S>
iapf::Scenario<S> make_swarm_world(const SwarmWorldOptions& opt, SwarmWorldStats& stats) {
  using iapf::Vec3;
  if (opt.n == 0) throw std::invalid_argument("swarm world: N must be >= 1");
  if (opt.n > std::numeric_limits<std::uint32_t>::max() ||
      opt.m > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("swarm world: N and M must fit 32 bits");
  stats = SwarmWorldStats{};
  iapf::Scenario<S> sc;
  sc.name = "swarm";
  sc.controller = diamond_params<S>();
  sc.dynamics.max_speed = 10;
  sc.dt = S(0.05);
  sc.duration = S(1e9);
  sc.safety_distance = 2;
  sc.stop.when_all_arrived = false;
  sc.metrics.enabled = opt.metrics;
  const std::size_t n = opt.n, m = opt.m;
  const S cell = static_cast<S>(opt.cell);
  // From N only: UAV density is fixed (N cell^3 = S^2 H).
  const S H = opt.band > 0 ? static_cast<S>(opt.band) : cell * std::cbrt(static_cast<S>(n));
  const S L = opt.band > 0 ? std::sqrt(static_cast<S>(n) * cell * cell * cell / H) : H;
  stats.side = static_cast<double>(L);
  stats.height = static_cast<double>(H);
  stats.obstacles_per_cell3 = static_cast<double>(m) / static_cast<double>(n);
  std::seed_seq seq{static_cast<std::uint32_t>(opt.seed),
                    static_cast<std::uint32_t>(opt.seed >> 32), static_cast<std::uint32_t>(n),
                    static_cast<std::uint32_t>(m), 0x1a9f5eedu};
  std::mt19937_64 g(seq);
  std::uniform_real_distribution<S> u(0, L), h(0, H), jitter(-25, 25);

  // Obstacles: M in the same box, the mix of bench_simulator.cpp.
  sc.obstacles.reserve(m);
  for (std::size_t o = 0; o < m; ++o) {
    iapf::ObstacleTrack<S> t;
    switch (o % 3) {
      case 0:
        t.body.shape = iapf::ObstacleShape::sphere;
        t.body.radius = 5;
        t.body.position = Vec3<S>(u(g), u(g), 10 + h(g));
        break;
      case 1:
        t.body.shape = iapf::ObstacleShape::cylinder;
        t.body.radius = 5;
        t.body.height = H + 20;  // from the ground to 10 m above the band
        t.body.position = Vec3<S>(u(g), u(g), 0);
        break;
      default:
        t.body.shape = iapf::ObstacleShape::hemisphere;
        t.body.radius = 10;
        t.body.position = Vec3<S>(u(g), u(g), 0);
        break;
    }
    if (o % 8 == 0 && t.body.shape == iapf::ObstacleShape::sphere) {
      t.moving = true;
      t.end = t.body.position + Vec3<S>(-100, 100, 0);
      t.speed = 5;
      ++stats.moving;
    }
    sc.obstacles.push_back(t);
  }
  std::vector<iapf::Obstacle<S>> at0(m);
  for (std::size_t o = 0; o < m; ++o) at0[o] = sc.obstacles[o].at(0);
  detail::ObstacleColumns<S> columns(sc.obstacles, S(20));
  const auto clear = [&](const Vec3<S>& p) {  // >= 5 m from every obstacle surface at t = 0
    bool ok = true;
    columns.for_each_near(p, S(5), [&](std::uint32_t o) {
      ok = ok && iapf::closest_surface_point(at0[o], p).signed_distance > 5;
    });
    return ok;
  };

  // Starts: uniform in the band, >= 6 m apart, clear; targets clear, moved if need be. Bounded: a
  // world whose obstacles leave no room fails instead of looping forever.
  std::vector<Vec3<S>> starts, targets;
  starts.reserve(n);
  targets.reserve(n);
  detail::PointBuckets<S> buckets(Vec3<S>(0, 0, 10), Vec3<S>(L, L, H + 10), cell);
  const std::size_t max_attempts = 2000 * n + 100000;
  while (starts.size() < n) {
    if (++stats.start_attempts > max_attempts)
      throw std::runtime_error("swarm world: placed only " + std::to_string(starts.size()) +
                               " of " + std::to_string(n) + " starts in " +
                               std::to_string(max_attempts) +
                               " draws (obstacles too dense for the 5 m clearance)");
    const Vec3<S> p(u(g), u(g), 10 + h(g));
    bool ok = true;
    buckets.for_each_near(p, S(6),
                          [&](std::uint32_t j) { ok = ok && (p - starts[j]).norm() >= 6; });
    if (!ok || !clear(p)) continue;
    // The target: 200 m along +x, or the first clear of 64 points moved by up to 25 m in y and
    // z (z kept >= 10 m). Rejecting the start instead would favour starts whose targets lie
    // beyond the obstacle field (see the top of this file).
    Vec3<S> target = p + Vec3<S>(200, 0, 0);
    bool found = clear(target);
    for (int t = 0; !found && t < 64; ++t) {
      target = p + Vec3<S>(200, jitter(g), jitter(g));
      target.z() = std::max(target.z(), S(10));
      found = clear(target);
    }
    if (!found) continue;
    stats.moved_targets += target != p + Vec3<S>(200, 0, 0);
    buckets.insert(static_cast<std::uint32_t>(starts.size()), p);
    starts.push_back(p);
    targets.push_back(target);
  }
  Vec3<S> centroid = Vec3<S>::Zero();
  for (const auto& p : starts) centroid += p / static_cast<S>(n);
  sc.uavs.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    iapf::UavSpec<S> spec;
    spec.start.position = starts[i];
    spec.start.velocity = Vec3<S>(1, 0, 0);
    spec.formation_offset = starts[i] - centroid;
    spec.target = targets[i];
    sc.uavs.push_back(spec);
  }

  // Points within r of p, as (squared distance, id), excluding `self`.
  std::vector<std::pair<S, std::uint32_t>> near;
  const auto within = [&](std::uint32_t self, S r) {
    near.clear();
    buckets.for_each_near(starts[self], r, [&](std::uint32_t j) {
      const S d2 = (starts[j] - starts[self]).squaredNorm();
      if (j != self && d2 <= r * r) near.emplace_back(d2, j);
    });
  };

  // The graph.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
  if (n > 1) {
    if (opt.graph == SwarmGraph::ring) {
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t s : {1, 2}) {
          const std::size_t j = (i + s) % n;
          if (j != i) links.emplace_back(std::min(i, j), std::max(i, j));
        }
    } else {
      const std::size_t k = std::min(opt.k, n - 1);
      for (std::uint32_t i = 0; i < n; ++i) {
        // Exact k nearest: every point within r is in the buckets over [p - r, p + r]; widen r
        // until k of them are within it.
        for (S r = S(1.5) * cell;; r *= 2) {
          within(i, r);
          if (near.size() >= k) break;
        }
        std::partial_sort(near.begin(), near.begin() + static_cast<long>(k), near.end());
        for (std::size_t q = 0; q < k; ++q)
          links.emplace_back(std::min(i, near[q].second), std::max(i, near[q].second));
      }
    }
    std::sort(links.begin(), links.end());
    links.erase(std::unique(links.begin(), links.end()), links.end());

    // validate() requires a spanning tree; a k-nearest graph can fall apart into a few clusters.
    // Join each cluster to the UAV nearest to one of its members outside it (a short link, as a
    // formation would add), until one remains; the number of links added is reported.
    detail::UnionFind uf(n);
    for (const auto& [i, j] : links) uf.unite(i, j);
    for (std::uint32_t i = 0; i < n; ++i) stats.components += uf.find(i) == i;
    for (bool joined = true; joined;) {
      joined = false;
      std::vector<std::uint32_t> size(n, 0), first(n, std::numeric_limits<std::uint32_t>::max());
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t r = uf.find(i);
        ++size[r];
        first[r] = std::min(first[r], i);
      }
      const std::uint32_t main = static_cast<std::uint32_t>(
          std::max_element(size.begin(), size.end()) - size.begin());
      for (std::uint32_t r = 0; r < n; ++r) {
        if (size[r] == 0 || uf.find(r) == uf.find(main)) continue;
        const std::uint32_t a = first[r];
        if (uf.find(a) == uf.find(main)) continue;
        std::uint32_t best = a;
        for (S rad = S(1.5) * cell; best == a; rad *= 2) {
          within(a, rad);
          S bd = std::numeric_limits<S>::max();
          for (const auto& [d2, j] : near)
            if (uf.find(j) != uf.find(a) && d2 < bd) {
              bd = d2;
              best = j;
            }
        }
        links.emplace_back(std::min(a, best), std::max(a, best));
        uf.unite(a, best);
        ++stats.bridges;
        joined = true;
      }
    }
    std::sort(links.begin(), links.end());
  }
  stats.edges = links.size();
  sc.edges.reserve(links.size());
  for (const auto& [i, j] : links) sc.edges.push_back({i, j, S(2), std::nullopt});

  // What each UAV sees at t = 0.
  const S range = sc.effective_sensing_range();
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const auto& [i, j] : links) {
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  double sensed = 0, linked = 0, linked_sensed = 0, in_range = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    within(i, range);
    sensed += static_cast<double>(near.size());
    linked += static_cast<double>(adj[i].size());
    for (std::uint32_t j : adj[i]) linked_sensed += (starts[j] - starts[i]).norm() <= range;
    columns.for_each_near(starts[i], sc.controller.repulsive.d_max, [&](std::uint32_t o) {
      in_range += iapf::closest_surface_point(at0[o], starts[i]).signed_distance <=
                  sc.controller.repulsive.d_max;
    });
  }
  const double dn = static_cast<double>(n);
  stats.sensed = sensed / dn;
  stats.linked = linked / dn;
  stats.linked_sensed = linked_sensed / dn;
  stats.link_fraction = sensed > 0 ? linked_sensed / sensed : 0;
  stats.obstacles_in_range = in_range / dn;
  return sc;
}

}  // namespace iapf_bench
