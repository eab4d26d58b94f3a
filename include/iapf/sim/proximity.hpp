// Who is close to whom at one instant: what the run statistics and the formation metrics need
// from the geometry (closest UAV pair, closest UAV-obstacle pair, each obstacle's nearest UAV,
// pairs within the safety distance, UAVs inside obstacles). Computed either by the all-pairs scan
// below, O(n^2 + n m), or by the broadphase (broadphase.hpp) in O((n + m) log), with the same
// result bit for bit: the same distance expressions, and ties broken by the same index order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "iapf/obstacles.hpp"
#include "iapf/types.hpp"

namespace iapf {

/// Closest pair of UAVs at one instant.
template <class S>
struct Separation {
  S distance = std::numeric_limits<S>::infinity();
  int uav_a = -1, uav_b = -1;  ///< ids (1-based), uav_a < uav_b
};

/// Smallest signed distance from a UAV to an obstacle surface at one instant (< 0: inside).
template <class S>
struct Clearance {
  S distance = std::numeric_limits<S>::infinity();
  int uav = -1;       ///< id (1-based)
  int obstacle = -1;  ///< index (0-based, as in the scenario's list)
};

/// The nearest body to something: its distance and 0-based index (-1: none).
template <class S>
struct Nearest {
  S distance = std::numeric_limits<S>::infinity();
  int index = -1;
  /// Strictly better: smaller distance, ties to the smaller index (NaN is never better).
  bool improved_by(S d, int i) const noexcept {
    return d < distance || (d == distance && index >= 0 && i < index);
  }
};

/// Pairs of 0-based indices, kept sorted: (uav a, uav b) with a < b, or (obstacle, uav).
using IndexPair = std::pair<std::uint32_t, std::uint32_t>;

/// One instant's proximity. Buffers are reused from call to call: sized once, no allocation
/// while the lists stay within their reserved capacity (see reserve()).
template <class S>
struct Proximity {
  Separation<S> separation;
  Clearance<S> clearance;
  std::vector<Nearest<S>> uav_nearest;       ///< per UAV: the nearest other UAV
  std::vector<Nearest<S>> obstacle_nearest;  ///< per obstacle: the UAV nearest its surface
  std::vector<IndexPair> close_pairs;        ///< UAV pairs (a < b) closer than the safety distance
  std::vector<IndexPair> inside_pairs;       ///< (obstacle, UAV) with signed distance <= 0

  /// n UAVs, m obstacles; room for n close pairs and n inside pairs before the lists allocate.
  void reserve(std::size_t n, std::size_t m) {
    uav_nearest.reserve(n);
    obstacle_nearest.reserve(m);
    close_pairs.reserve(n);
    inside_pairs.reserve(n);
  }
};

namespace detail {

/// separation and clearance from the per-body nearest lists, with the all-pairs scan's tie-break
/// (lexicographically smallest pair among the minimal distances; see docs/performance.md).
template <class S>
void reduce_proximity(Proximity<S>& px) noexcept {
  px.separation = Separation<S>();
  for (std::size_t i = 0; i < px.uav_nearest.size(); ++i) {
    const Nearest<S>& nb = px.uav_nearest[i];
    if (nb.index < 0) continue;
    const int a = static_cast<int>(i) < nb.index ? static_cast<int>(i) : nb.index;
    const int b = static_cast<int>(i) < nb.index ? nb.index : static_cast<int>(i);
    const Separation<S>& s = px.separation;
    if (nb.distance < s.distance ||
        (nb.distance == s.distance && (a + 1 < s.uav_a || (a + 1 == s.uav_a && b + 1 < s.uav_b))))
      px.separation = {nb.distance, a + 1, b + 1};
  }
  px.clearance = Clearance<S>();
  for (std::size_t o = 0; o < px.obstacle_nearest.size(); ++o) {
    const Nearest<S>& nb = px.obstacle_nearest[o];
    if (nb.index < 0) continue;
    const Clearance<S>& c = px.clearance;
    if (nb.distance < c.distance || (nb.distance == c.distance && nb.index + 1 < c.uav))
      px.clearance = {nb.distance, nb.index + 1, static_cast<int>(o)};
  }
}

}  // namespace detail

/// The reference: every UAV pair and every UAV-obstacle pair, O(n^2 + n m). `safety_distance`
/// defines close_pairs (distance < it). UAVs with a non-finite position take part in nothing.
template <class S>
void all_pairs_proximity(Span<const AgentState<S>> states, Span<const Obstacle<S>> obstacles,
                         S safety_distance, Proximity<S>& px) noexcept {
  const std::size_t n = states.size(), m = obstacles.size();
  px.uav_nearest.assign(n, Nearest<S>());
  px.obstacle_nearest.assign(m, Nearest<S>());
  px.close_pairs.clear();
  px.inside_pairs.clear();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const S d = (states[i].position - states[j].position).norm();
      if (px.uav_nearest[i].improved_by(d, static_cast<int>(j)))
        px.uav_nearest[i] = {d, static_cast<int>(j)};
      if (px.uav_nearest[j].improved_by(d, static_cast<int>(i)))
        px.uav_nearest[j] = {d, static_cast<int>(i)};
      if (d < safety_distance)
        px.close_pairs.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  for (std::size_t o = 0; o < m; ++o)
    for (std::size_t i = 0; i < n; ++i) {
      // A non-finite position is at no distance (surface queries assume finite input).
      if (!detail::all_finite(states[i].position)) continue;
      const S d = closest_surface_point(obstacles[o], states[i].position).signed_distance;
      if (px.obstacle_nearest[o].improved_by(d, static_cast<int>(i)))
        px.obstacle_nearest[o] = {d, static_cast<int>(i)};
      if (d <= S(0))
        px.inside_pairs.emplace_back(static_cast<std::uint32_t>(o), static_cast<std::uint32_t>(i));
    }
  detail::reduce_proximity(px);
}

/// Number of entries of sorted `now` that are not in sorted `before` (new episodes).
inline std::size_t count_new(const std::vector<IndexPair>& now,
                             const std::vector<IndexPair>& before) noexcept {
  std::size_t fresh = 0, k = 0;
  for (const IndexPair& p : now) {
    while (k < before.size() && before[k] < p) ++k;
    if (k == before.size() || before[k] != p) ++fresh;
  }
  return fresh;
}

}  // namespace iapf
