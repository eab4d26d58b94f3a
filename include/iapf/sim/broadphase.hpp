// Broadphase and neighbour search of the simulator: which obstacles can act on a UAV (within
// d_omax of its surface, Eq. 16), which UAVs it senses (N_bar_i(t) of Eq. 27), and the exact
// nearest-body queries behind the run metrics. UAVs live in a column grid rebuilt every step
// (spatial_grid.hpp); obstacles in two column grids of boxes (box_grid.hpp): the static ones built
// once, the moving ones rebuilt every step from their current boxes.
//
// Culling is conservative: a body is dropped only when a lower bound of its distance (box
// distance) exceeds the query radius plus a rounding slack (box.hpp), and every candidate then
// gets the exact test the all-pairs code applies. Candidates are handed out in index order, so
// sums over them run in the same order as over the full lists and results are bit-identical to
// the all-pairs simulation (tested).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "iapf/sim/box_grid.hpp"
#include "iapf/obstacles.hpp"
#include "iapf/sim/proximity.hpp"
#include "iapf/sim/spatial_grid.hpp"
#include "iapf/types.hpp"

namespace iapf {

template <class S>
class Broadphase {
 public:
  /// n UAVs, m obstacles, `moving[o]` true for the obstacles that move. Builds the static grid.
  /// `obstacle_cell` [m]: column side of the obstacle grids, about twice the usual query radius.
  void reset(std::size_t n, Span<const Obstacle<S>> obstacles, const std::vector<char>& moving,
             S obstacle_cell = S(40)) {
    cell_ = obstacle_cell;
    grid_.reserve(n);
    moving_ = moving;
    moving_ids_.clear();
    for (std::size_t o = 0; o < moving.size(); ++o)
      if (moving[o]) moving_ids_.push_back(static_cast<std::uint32_t>(o));
    any_moving_ = !moving_ids_.empty();
    const std::size_t m = obstacles.size();
    const std::size_t moving_count =
        static_cast<std::size_t>(std::count(moving.begin(), moving.end(), char(1)));
    static_grid_.reserve(m);
    // Moving boxes are re-listed every step: room for the most columns each can ever cover.
    moving_grid_.reserve(moving_count, BoxGrid<S>::kMaxColumns * moving_count + 16);
    static_grid_.build(
        m, [&](std::size_t o) { return moving_[o] ? Box3<S>() : bounding_box(obstacles[o]); },
        cell_);
    update_obstacles(obstacles);
  }

  /// Re-lists the moving obstacles from their current positions.
  void update_obstacles(Span<const Obstacle<S>> obstacles) {
    if (!any_moving_) return;
    // Over the moving ones only (ids 0..k-1 of moving_ids_): O(moving) per step, not O(m).
    moving_grid_.build(
        moving_ids_.size(), [&](std::size_t k) { return bounding_box(obstacles[moving_ids_[k]]); },
        cell_);
  }

  /// Rebuilds the UAV grid from the current positions, columns of side `cell` [m].
  void update_uavs(Span<const AgentState<S>> states, S cell) {
    grid_.build(
        states.size(), [&](std::size_t i) -> const Vec3<S>& { return states[i].position; }, cell);
  }

  /// Appends to `out`, in increasing order, every obstacle whose surface may be within `radius`
  /// of p (a superset of those that are; the caller applies the exact test).
  void obstacles_near(const Vec3<S>& p, S radius, std::vector<std::uint32_t>& out) const {
    const std::size_t first = out.size();
    const S r = radius + detail::query_slack(radius, p.cwiseAbs().maxCoeff());
    const auto push = [&](std::size_t o) { out.push_back(static_cast<std::uint32_t>(o)); };
    static_grid_.for_each_within(p, r, push);
    if (any_moving_)
      moving_grid_.for_each_within(p, r, [&](std::size_t k) { out.push_back(moving_ids_[k]); });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  }

  /// UAV `self`'s sensing pass. Appends to `sensed`, in increasing order, every UAV j != self
  /// with ||x_j - x_self|| <= range (the all-pairs test, same expression), appends to `close`
  /// every j > self closer than `safety`, and returns the nearest other UAV (as nearest_uav()).
  /// One grid pass serves all three whenever some UAV is within range and safety <= range.
  Nearest<S> sense(Span<const AgentState<S>> states, std::size_t self, S range, S safety,
                   std::vector<std::uint32_t>& sensed, std::vector<IndexPair>& close) const {
    const auto grid_pass = [&](const Vec3<S>& p, S r, const auto& visit) {
      grid_.for_each_near(Box3<S>{p, p}, r, visit);
    };
    return sense_over(states, self, range, safety, grid_pass, false, sensed, close);
  }

  /// sense() over a candidate list instead of the grid (candidate_lists.hpp): `candidates`, in
  /// increasing order, must hold every UAV within range of `self` (plus the query slack); a
  /// non-finite candidate is skipped, as the grid never stores one. The same results, bit for
  /// bit: the same exact tests, and the lists come out sorted.
  Nearest<S> sense_listed(Span<const AgentState<S>> states, std::size_t self, S range, S safety,
                          Span<const std::uint32_t> candidates,
                          std::vector<std::uint32_t>& sensed,
                          std::vector<IndexPair>& close) const {
    const auto list_pass = [&](const Vec3<S>&, S, const auto& visit) {
      for (const std::uint32_t j : candidates) visit(j, states[j].position);
    };
    return sense_over(states, self, range, safety, list_pass, true, sensed, close,
                      candidates.size());
  }

  /// Appends to `out`, in increasing order, every UAV j != self whose position is within
  /// `radius` (plus the query slack) of UAV self's: a candidate list for sense_listed().
  void uavs_within(Span<const AgentState<S>> states, std::size_t self, S radius,
                   std::vector<std::uint32_t>& out) const {
    const Vec3<S>& p = states[self].position;
    if (!detail::all_finite(p)) return;
    const std::size_t first = out.size();
    const S r = radius + detail::query_slack(radius, p.cwiseAbs().maxCoeff());
    const S r2 = r * r;
    grid_.for_each_near(Box3<S>{p, p}, r, [&](std::size_t j, const Vec3<S>& q) {
      if (j != self && (q - p).squaredNorm() <= r2) out.push_back(static_cast<std::uint32_t>(j));
    });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  }

  /// The UAV nearest to UAV `self` (distance ||x_self - x_j||, ties to the smaller index) and,
  /// appended to `close` in increasing order, every j > self closer than `safety` to it. Exact:
  /// the search box grows until it holds the best candidate's whole ball.
  Nearest<S> nearest_uav(Span<const AgentState<S>> states, std::size_t self, S safety,
                         std::vector<IndexPair>& close) const {
    const Vec3<S>& p = states[self].position;
    if (!detail::all_finite(p)) return {};
    S r = initial_radius(safety);
    for (;;) {
      Nearest<S> best;
      const std::size_t first = close.size();
      const S reach = r + detail::query_slack(r, p.cwiseAbs().maxCoeff());
      const Box3<S> box = Box3<S>::around(p, reach);
      grid_.for_each_near(Box3<S>{p, p}, reach, [&](std::size_t j, const Vec3<S>& q) {
        if (j == self) return;
        const S d = (p - q).norm();
        if (best.improved_by(d, static_cast<int>(j))) best = {d, static_cast<int>(j)};
        if (j > self && d < safety)
          close.emplace_back(static_cast<std::uint32_t>(self), static_cast<std::uint32_t>(j));
      });
      if (finished(best, r, box)) {
        std::sort(close.begin() + static_cast<std::ptrdiff_t>(first), close.end());
        return best;
      }
      close.resize(first);
      r = grow(best, r);
    }
  }

  /// The UAV nearest to the surface of obstacle o (closest_surface_point's signed distance, ties
  /// to the smaller index) and, appended to `inside` in increasing order, every UAV at signed
  /// distance <= 0 (as (o, uav)). Exact, by the same growing search around the obstacle's box.
  /// `hint` > 0: a first search radius likely to hold the answer, e.g. the previous step's
  /// distance plus how far the bodies can have moved since (one round instead of several).
  Nearest<S> nearest_uav(const Obstacle<S>& obstacle, std::uint32_t o,
                         std::vector<IndexPair>& inside, S hint = S(0)) const {
    const Box3<S> body = bounding_box(obstacle);
    S r = hint > S(0) && hint < std::numeric_limits<S>::max() ? hint : initial_radius(S(0));
    for (;;) {
      Nearest<S> best;
      const std::size_t first = inside.size();
      const S reach = r + detail::query_slack(r, body.magnitude());
      const Box3<S> box = body.inflated(reach);
      const S reach2 = reach * reach;
      grid_.for_each_near(body, reach, [&](std::size_t j, const Vec3<S>& q) {
        // The box distance bounds the surface distance from below: farther than reach cannot
        // matter in this round (a later, larger round sees it again).
        if (body.squared_distance(q) > reach2) return;
        const S d = closest_surface_point(obstacle, q).signed_distance;
        if (best.improved_by(d, static_cast<int>(j))) best = {d, static_cast<int>(j)};
        if (d <= S(0)) inside.emplace_back(o, static_cast<std::uint32_t>(j));
      });
      if (finished(best, r, box)) {
        std::sort(inside.begin() + static_cast<std::ptrdiff_t>(first), inside.end());
        return best;
      }
      inside.resize(first);
      r = grow(best, r);
    }
  }

  /// The obstacle whose surface is nearest to p (closest_surface_point's signed distance, ties to
  /// the smaller index), exact, by a growing search of the obstacle grids; `hint` > 0 as in
  /// nearest_uav(). The candidates go through `scratch` (sized for every obstacle at set-up).
  Nearest<S> nearest_obstacle(const Vec3<S>& p, Span<const Obstacle<S>> obstacles, S hint,
                              std::vector<std::uint32_t>& scratch) const {
    if (obstacles.empty() || !detail::all_finite(p)) return {};
    Box3<S> all = static_grid_.bounds();
    if (any_moving_) all.extend(moving_grid_.bounds());
    S r = hint > S(0) && hint < std::numeric_limits<S>::max() ? hint : S(0.5) * cell_;
    for (;;) {
      scratch.clear();
      obstacles_near(p, r, scratch);
      Nearest<S> best;
      for (std::uint32_t o : scratch) {
        const S d = closest_surface_point(obstacles[o], p).signed_distance;
        if (best.improved_by(d, static_cast<int>(o))) best = {d, static_cast<int>(o)};
      }
      // Every obstacle at the best distance or closer was a candidate (box distance <= surface
      // distance), or the search ball already held every obstacle.
      if ((best.index >= 0 && best.distance <= r) || Box3<S>::around(p, r).contains(all) ||
          !(r < std::numeric_limits<S>::max()))
        return best;
      r = best.index >= 0 && best.distance > r ? best.distance : S(4) * r;
    }
  }

  const PointGrid<S>& grid() const noexcept { return grid_; }
  /// Every UAV index once, in the grid's spatial order (see PointGrid::order()).
  const std::vector<std::uint32_t>& uav_order() const noexcept { return grid_.order(); }

  /// The pass behind sense() and sense_listed(): `candidates(p, r, visit)` calls
  /// visit(j, x_j) for a superset of the UAVs within r of p, in increasing j when `in_order`
  /// (then nothing needs sorting). `at_most`, when known (a list's length), bounds the visits:
  /// the sensed ids are then written into room made once, not pushed one by one (GCC keeps
  /// push_back's growth path out of line: a call per sensed UAV, ~4 % of the swarm's control
  /// pass, docs/performance.md).
  template <class Candidates>
  Nearest<S> sense_over(Span<const AgentState<S>> states, std::size_t self, S range, S safety,
                        const Candidates& candidates, bool in_order,
                        std::vector<std::uint32_t>& sensed, std::vector<IndexPair>& close,
                        std::size_t at_most = 0) const {
    const Vec3<S>& p = states[self].position;
    if (!detail::all_finite(p)) return {};  // at no distance from anyone: senses nothing
    const std::size_t first_sensed = sensed.size(), first_close = close.size();
    const bool fused = safety <= range;
    const bool bounded = at_most > 0;
    if (bounded) sensed.resize(first_sensed + at_most);
    std::uint32_t* const room = bounded ? sensed.data() + first_sensed : nullptr;
    std::size_t written = 0;
    Nearest<S> best;
    const S r = range + detail::query_slack(range, p.cwiseAbs().maxCoeff());
    const S r2 = r * r;
    candidates(p, r, [&](std::size_t j, const Vec3<S>& q) {
      // Beyond r (> range by the slack), or not finite: neither sensed nor close, and the
      // nearest only matters when it is within range. The square root (= norm(), bit for bit)
      // only for the rest.
      const S d2 = (q - p).squaredNorm();
      if (!(d2 <= r2) || j == self || !detail::all_finite(q)) return;
      const S d = std::sqrt(d2);
      if (best.improved_by(d, static_cast<int>(j))) best = {d, static_cast<int>(j)};
      if (d <= range) {
        if (bounded)
          room[written++] = static_cast<std::uint32_t>(j);
        else
          sensed.push_back(static_cast<std::uint32_t>(j));
      }
      if (fused && j > self && d < safety)
        close.emplace_back(static_cast<std::uint32_t>(self), static_cast<std::uint32_t>(j));
    });
    if (bounded) sensed.resize(first_sensed + written);
    if (!in_order)
      std::sort(sensed.begin() + static_cast<std::ptrdiff_t>(first_sensed), sensed.end());
    if (fused && best.index >= 0 && best.distance <= range) {  // the pass held the whole ball
      if (!in_order)
        std::sort(close.begin() + static_cast<std::ptrdiff_t>(first_close), close.end());
      return best;
    }
    close.resize(first_close);
    return nearest_uav(states, self, safety, close);
  }

 private:
  S initial_radius(S at_least) const noexcept {
    const S r = S(0.5) * grid_.cell();
    return r > at_least ? r : (at_least > S(0) ? at_least : S(1));
  }
  /// Done when every body at the best distance or closer was inside the box (best <= r), or the
  /// box held every stored UAV.
  bool finished(const Nearest<S>& best, S r, const Box3<S>& box) const noexcept {
    return (best.index >= 0 && best.distance <= r) || grid_.size() == 0 ||
           box.contains(grid_.bounds());
  }
  static S grow(const Nearest<S>& best, S r) noexcept {
    // The best so far bounds the answer: one more query with that radius settles it.
    if (best.index >= 0 && best.distance > r && best.distance < std::numeric_limits<S>::max())
      return best.distance;
    return S(4) * r;
  }

  PointGrid<S> grid_;
  BoxGrid<S> static_grid_, moving_grid_;
  S cell_ = S(40);
  std::vector<char> moving_;
  std::vector<std::uint32_t> moving_ids_;  ///< indices of the moving obstacles, increasing
  bool any_moving_ = false;
};

}  // namespace iapf
