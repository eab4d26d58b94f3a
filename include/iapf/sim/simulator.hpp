// Steps every UAV of a scenario with the same per-UAV Controller, exactly as each UAV would run it
// on board: from its own state, the time-stamped messages of its graph neighbours, the UAVs within
// sensing range and the obstacles it senses. Synchronous update: all controls of a step are
// computed from the same snapshot, then every UAV is integrated (Eq. 2). No I/O; recording is the
// caller's.
//
// Scale. A broadphase (broadphase.hpp) hands each controller only the obstacles within d_omax and
// the UAVs within sensing range, and serves the run metrics' nearest-body queries, so a step costs
// O(n log m + n k) instead of O(n^2 + n m). UAVs are stepped in parallel on a fixed thread pool.
// Neither changes a single bit of the result: every controller sees the same inputs in the same
// order as with all-pairs scanning on one thread (SimulatorOptions; tested).
//
// Beyond the paper (each off by default, and then without effect on a single bit): a radio with
// broadcast period, delay, jitter, bursty loss and range (Scenario::communication,
// communication.hpp), noise on the sensed states (Scenario::sensing_noise, sensing.hpp) and a
// first-order lag of the achieved acceleration (DynamicsParams::acceleration_lag). Their random
// draws are counter-based, so they too give the same result for any thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/fcl/distance.hpp"
#include "iapf/sim/broadphase.hpp"
#include "iapf/sim/candidate_lists.hpp"
#include "iapf/sim/communication.hpp"
#include "iapf/sim/metrics.hpp"
#include "iapf/sim/proximity.hpp"
#include "iapf/sim/scenario.hpp"
#include "iapf/sim/sensing.hpp"
#include "iapf/sim/swept.hpp"
#include "iapf/sim/thread_pool.hpp"

// A hint to fetch memory early; nothing on compilers without the builtin.
#if defined(__GNUC__) || defined(__clang__)
#define IAPF_PREFETCH(address) __builtin_prefetch(address)
#else
#define IAPF_PREFETCH(address) ((void)(address))
#endif

namespace iapf {

/// Thrown by Simulator for an invalid scenario; issues() lists every problem with its key path.
class ScenarioError : public std::invalid_argument {
 public:
  explicit ScenarioError(ConfigIssues issues)
      : std::invalid_argument(summary(issues)), issues_(std::move(issues)) {}
  const ConfigIssues& issues() const noexcept { return issues_; }

 private:
  static std::string summary(const ConfigIssues& issues) {
    std::string s = "invalid scenario:";
    for (const auto& i : issues) s += "\n  " + i.path + ": " + i.message;
    return s;
  }
  ConfigIssues issues_;
};

/// How a Simulator computes, never what: every choice gives bit-identical trajectories and metrics.
struct SimulatorOptions {
  /// Threads stepping the UAVs, the caller's included; 0: std::thread::hardware_concurrency().
  /// Started only for scenes with work to share (Simulator::threads()).
  unsigned threads = 1;
  /// true: grid culling, where it pays (see broadphase_min_bodies); false: every UAV checks every
  /// UAV and obstacle (the O(n^2 + n m) reference the broadphase is tested against).
  bool broadphase = true;
  /// With fewer bodies than this (UAVs + obstacles), every pair is scanned even when broadphase
  /// is true: building and querying the grids then costs more than the scan (the diamond, 4 UAVs
  /// and 8 obstacles: 3.3 instead of 4.1 us per step; docs/performance.md). 0: the grids
  /// whatever the size.
  std::size_t broadphase_min_bodies = 64;
  /// With the broadphase: each UAV keeps its candidate UAVs and obstacles, with a skin, over
  /// several steps (candidate_lists.hpp), instead of querying the grids at every step.
  bool candidate_lists = true;
  /// Entries per work chunk of 64 UAVs the candidate lists may grow by after the first step
  /// (beyond twice their first size) before a UAV is served by the grids again. Tests set 0.
  std::size_t candidate_list_room = 2048;
  /// How the pool's worker threads are started (nullptr: std::thread). Tests inject a failure.
  ThreadStarter start_thread = nullptr;
};

/// The controller type the simulator runs: the backend of Scenario::distance_backend chosen at
/// run time (SelectableDistance), so that one type serves every scenario.
template <class S, class Distance = SelectableDistance>
using SimController = Controller<S, Distance>;

/// `Distance`: the controllers' distance policy (see ClosedFormDistance, iapf/obstacles.hpp),
/// built as `Distance{scenario.distance_backend}`. The default, SelectableDistance, calls FCL
/// for the fcl backend, so a program using it links FCL; iapf_sim passes its own policy, which
/// loads the FCL backend only when a scenario asks for it (src/cli/fcl_backend.hpp).
template <class S, class Distance = SelectableDistance>
class Simulator {
 public:
  /// Validates the scenario (throws ScenarioError listing every problem) and sets up one
  /// Controller per UAV. All buffers are sized here: step() allocates nothing. Throws
  /// std::system_error when a worker thread cannot be started (options.threads too many for the
  /// system's limits), std::bad_alloc when memory runs out; no thread is left running.
  explicit Simulator(Scenario<S> scenario, SimulatorOptions options = {})
      : Simulator(checked(std::move(scenario)), options, Validated{}) {}

  /// The same without exceptions: nullptr, and every problem in `issues`, when the scenario is
  /// invalid (the issues vocabulary of the core: iapf::validate, Controller::issues()). Set-up
  /// failures of the system (a thread, memory) still throw, as in the constructor.
  static std::unique_ptr<Simulator> create(Scenario<S> scenario, ConfigIssues& issues,
                                           SimulatorOptions options = {}) {
    issues = validate(scenario);
    if (!issues.empty()) return nullptr;
    return std::unique_ptr<Simulator>(new Simulator(std::move(scenario), options, Validated{}));
  }

 private:
  struct Validated {};
  static Scenario<S> checked(Scenario<S> sc) {
    ConfigIssues issues = validate(sc);
    if (!issues.empty()) throw ScenarioError(std::move(issues));
    return sc;
  }
  Simulator(Scenario<S> scenario, SimulatorOptions options, Validated)
      : sc_(std::move(scenario)), options_(options) {
    const std::size_t n = sc_.size(), m = sc_.obstacles.size();
    grids_ = options_.broadphase && n + m >= options_.broadphase_min_bodies;
    controllers_.reserve(n);
    std::size_t max_links = 0;
    const SparseGraph<S> links = graph_links(sc_);  // built once: O(n + e) per-UAV link lists
    for (std::size_t k = 0; k < n; ++k) {
      controllers_.emplace_back(sc_.controller, make_setup(sc_, links, k),
                                Distance{sc_.distance_backend});
      const std::size_t l = controllers_.back().setup().links.size();
      max_links = l > max_links ? l : max_links;
    }
    // The radio: link e = link_start_[i] + k is UAV i's k-th link (its setup's order).
    ideal_links_ = sc_.communication.ideal();
    noise_ = sc_.sensing_noise.enabled();
    lag_ = sc_.dynamics.acceleration_lag > S(0);
    link_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k)
      link_start_[k + 1] = link_start_[k] + controllers_[k].setup().links.size();
    // Every UAV's link targets in one array, in UAV order: the pass visits UAVs in spatial
    // order, and each controller's own link list was a cache miss of its own (perf).
    link_neighbour_.resize(link_start_[n]);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t l = 0; l < controllers_[k].setup().links.size(); ++l)
        link_neighbour_[link_start_[k] + l] =
            static_cast<std::uint32_t>(controllers_[k].setup().links[l].neighbour - 1);
    if (!ideal_links_) radio_.reset(sc_.communication, sc_.dt, link_start_[n]);
    achieved_.assign(lag_ ? n : 0, Vec3<S>::Zero());
    states_.resize(n);
    memory_.resize(n);
    targets_.resize(n);
    offsets_.resize(n);
    expected_velocity_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      states_[k] = sc_.uavs[k].start;
      targets_[k] = sc_.uavs[k].target;
      offsets_[k] = sc_.uavs[k].formation_offset;
      expected_velocity_[k] = sc_.uavs[k].expected_velocity;
    }
    next_.resize(n);
    outputs_.resize(n);
    obstacles_.resize(m);
    moving_.resize(m);
    for (std::size_t o = 0; o < m; ++o) {
      moving_[o] = sc_.obstacles[o].moving ? 1 : 0;
      if (moving_[o]) moving_ids_.push_back(static_cast<std::uint32_t>(o));
    }
    moving_chunks_ = (moving_ids_.size() + kObstacleChunk - 1) / kObstacleChunk;

    // The pool's workers only when a step has work to share (several UAV chunks, or many
    // obstacles; see run_chunks): starting and joining a thread that never runs a chunk cost a
    // small run like the diamond 0.3-0.4 ms of its ~6.5 ms.
    uav_chunks_ = (n + kUavChunk - 1) / kUavChunk;
    obstacle_chunks_ = (m + kObstacleChunk - 1) / kObstacleChunk;
    const unsigned wanted =
        options_.threads != 0 ? options_.threads : std::thread::hardware_concurrency();
    parallel_ = wanted > 1 && (uav_chunks_ >= 2 || obstacle_chunks_ >= 4);
    pool_ = std::make_unique<ThreadPool>(parallel_ ? wanted : 1u, options_.start_thread);
    scratch_.resize(pool_->size());
    for (Scratch& w : scratch_) {
      w.inbox.reserve(max_links);
      w.sensed.reserve(n);
      w.near_obstacles.reserve(m);
      w.ids.reserve(n > m ? n : m);
      w.swept_ids.reserve(m);
      w.candidates.reserve(n > m ? n : m);
    }
    close_chunks_.resize(uav_chunks_);
    for (auto& c : close_chunks_) c.reserve(kUavChunk);
    swept_uav_chunks_.resize(uav_chunks_);
    swept_obstacle_chunks_.resize(uav_chunks_);
    for (auto& c : swept_uav_chunks_) c.reserve(kUavChunk);
    for (auto& c : swept_obstacle_chunks_) c.reserve(kUavChunk);
    swept_uav_.reserve(n);
    swept_obstacle_.reserve(n);
    inside_chunks_.resize(obstacle_chunks_);
    for (auto& c : inside_chunks_) c.reserve(kObstacleChunk);
    proximity_.reserve(n, m);
    proximity_.uav_nearest.resize(n);
    proximity_.obstacle_nearest.resize(m);
    lyapunov_ids_.reserve(m);

    // The obstacles each controller is handed: within its law's reach.
    const Algorithm alg = sc_.controller.algorithm;
    reach_ = alg == Algorithm::classic_apf ? sc_.controller.classic.influence_distance
             : alg == Algorithm::robust    ? sc_.controller.robust.obstacle_range
                                           : sc_.controller.repulsive.d_max;
    range_ = sc_.effective_sensing_range();
    max_step_ = sc_.dynamics.max_speed * sc_.dt;
    for (const ObstacleTrack<S>& t : sc_.obstacles)
      if (t.moving && t.speed * sc_.dt > max_obstacle_step_) max_obstacle_step_ = t.speed * sc_.dt;
    // How far a body can be at the end of a step from a contact during it (swept_contacts()).
    swept_obstacle_radius_ = S(1.01) * (max_step_ + max_obstacle_step_);
    swept_uav_radius_ = sc_.safety_distance + S(2.02) * max_step_;
    per_obstacle_ = !grids_ || sc_.metrics.enabled;
    uav_obstacle_nearest_.assign(per_obstacle_ ? 0 : n, Nearest<S>());
    obstacle_boxes_.resize(m);
    for (std::size_t o = 0; o < m; ++o) {
      obstacles_[o] = sc_.obstacles[o].at(time_);
      obstacle_boxes_[o] = bounding_box(obstacles_[o]);
    }
    if (grids_)
      // Obstacle columns twice the control reach: a range query reads 2 x 2 or 3 x 3 columns.
      broadphase_.reset(n, Span<const Obstacle<S>>(obstacles_.data(), m), moving_, S(2) * reach_);
    stats_ = RunStatistics<S>(n, sc_.stop.arrival_tolerance, sc_.stop.arrival_speed,
                              sc_.metrics.trapped_window, sc_.metrics.trapped_progress,
                              sc_.metrics.stagnation_speed);
    commands_.resize(n);
    acceleration_limit_ = effective_max_acceleration(sc_.controller);
    metrics_ = FormationMetrics<S>(sc_);
    // Candidate lists: skins of a tenth of the sensing range and a quarter of the obstacle
    // reach, at least four steps' motion, so that a list serves several steps.
    lists_ = grids_ && options_.candidate_lists && std::isfinite(range_) &&
             std::isfinite(reach_) && std::isfinite(max_step_) &&
             std::isfinite(max_obstacle_step_);
    if (lists_) {
      uav_skin_ = std::max(S(0.1) * range_, S(4) * max_step_);
      obstacle_skin_ = std::max(S(0.25) * reach_, S(4) * (max_step_ + max_obstacle_step_));
      lists_ = std::isfinite(range_ + uav_skin_) && std::isfinite(reach_ + obstacle_skin_);
    }
    if (lists_) {
      // The largest coordinate any obstacle's box reaches over its track (for lists_expired()).
      for (std::size_t o = 0; o < m; ++o)
        for (const S t : {S(0), std::numeric_limits<S>::max()}) {
          const Box3<S> b = bounding_box(sc_.obstacles[o].at(t));
          const S a = std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
          if (a > obstacle_magnitude_) obstacle_magnitude_ = a;
        }
      uav_lists_.reset(n, uav_chunks_);
      obstacle_lists_.reset(n, uav_chunks_);
      anchor_.assign(n, Vec3<S>::Zero());
      obstacle_anchor_.assign(moving_ids_.size(), Vec3<S>::Zero());
    }
    compute_controls();  // builds the candidate lists, growing them as needed...
    if (lists_) {        // ...and fixes their capacities: no step allocates
      uav_lists_.freeze(options_.candidate_list_room);
      obstacle_lists_.freeze(options_.candidate_list_room);
    }
    observe();
  }

 public:
  /// Advances one dt: integrates the controls computed for the current state, then computes the
  /// controls for the new state (so states(), outputs() and obstacles() always belong together).
  void step() noexcept {
    ++steps_;
    time_ = static_cast<S>(steps_) * sc_.dt;  // no drift from repeated addition
    run_chunks(uav_chunks_ + moving_chunks_, [this](std::size_t c, unsigned) {
      if (c < uav_chunks_) {
        const std::size_t end = chunk_end(c, kUavChunk, states_.size());
        for (std::size_t k = c * kUavChunk; k < end; ++k) {
          if (!lag_) {
            next_[k] = integrate(states_[k], outputs_[k].acceleration, sc_.dt, sc_.dynamics);
            continue;
          }
          const LaggedAcceleration<S> a = lag_acceleration(
              achieved_[k], outputs_[k].acceleration, sc_.dt, sc_.dynamics.acceleration_lag);
          achieved_[k] = a.next;
          next_[k] = integrate(states_[k], a.mean, sc_.dt, sc_.dynamics);
        }
      } else {  // only the moving obstacles change (static ones: at() is constant)
        const std::size_t b = c - uav_chunks_;
        const std::size_t end = chunk_end(b, kObstacleChunk, moving_ids_.size());
        for (std::size_t k = b * kObstacleChunk; k < end; ++k) {
          const std::uint32_t o = moving_ids_[k];
          obstacles_[o] = sc_.obstacles[o].at(time_);
          obstacle_boxes_[o] = bounding_box(obstacles_[o]);
        }
      }
    });
    states_.swap(next_);
    if (grids_)
      broadphase_.update_obstacles(Span<const Obstacle<S>>(obstacles_.data(), obstacles_.size()));
    compute_controls();
    observe();
  }

  S time() const noexcept { return time_; }
  std::size_t step_count() const noexcept { return steps_; }
  const Scenario<S>& scenario() const noexcept { return sc_; }
  const SimulatorOptions& options() const noexcept { return options_; }
  /// Whether this run uses the broadphase grids (options().broadphase and at least
  /// options().broadphase_min_bodies bodies) or scans every pair.
  bool uses_broadphase() const noexcept { return grids_; }
  /// Whether the candidate lists are in use (SimulatorOptions::candidate_lists and the
  /// broadphase, with finite ranges and speeds), and how often they were built so far.
  bool uses_candidate_lists() const noexcept { return lists_; }
  std::size_t candidate_list_builds() const noexcept { return list_builds_; }
  /// Candidate lists that outgrew their room (SimulatorOptions::candidate_list_room): those
  /// UAVs were served by the grid queries until the next build.
  std::size_t candidate_list_overflows() const noexcept {
    return uav_lists_.overflows() + obstacle_lists_.overflows();
  }
  /// Threads stepping the UAVs, the caller's included: options().threads resolved (0: all
  /// hardware threads) when the steps have work to share (more than 64 UAVs, or more than 768
  /// obstacles); otherwise 1, and no worker thread is started.
  unsigned threads() const noexcept { return pool_->size(); }
  const std::vector<AgentState<S>>& states() const noexcept { return states_; }
  const std::vector<ControlOutput<S>>& outputs() const noexcept { return outputs_; }
  /// Obstacles at the current time (moving ones at their current position and velocity).
  const std::vector<Obstacle<S>>& obstacles() const noexcept { return obstacles_; }
  const RunStatistics<S>& statistics() const noexcept { return stats_; }
  /// Streaming run metrics (docs/metrics.md), observed at every step unless
  /// scenario().metrics.enabled is false (then only its per-instant functions are meaningful).
  const FormationMetrics<S>& metrics() const noexcept { return metrics_; }
  /// Who was close to whom at the current time (what statistics() and metrics() consumed). With
  /// the broadphase and metrics.enabled false, only separation, clearance, uav_nearest and
  /// close_pairs are kept up to date (obstacle_nearest and inside_pairs feed only the metrics,
  /// and cost O(m) per step).
  const Proximity<S>& proximity() const noexcept { return proximity_; }
  const SimController<S, Distance>& controller(std::size_t k) const noexcept {
    return controllers_[k];
  }
  /// The radio's per-link state and counts (empty when scenario().communication is ideal()).
  /// Link e = link_index(i, k) is UAV i's k-th link (0-based i, controller(i).setup().links[k]).
  const LinkModel<S>& links() const noexcept { return radio_; }
  std::size_t link_index(std::size_t i, std::size_t k) const noexcept {
    return link_start_[i] + k;
  }
  /// The achieved acceleration of each UAV (the lag's state, dynamics.acceleration_lag > 0), at
  /// the end of the last step; the commanded outputs()[k].acceleration without a lag.
  Vec3<S> achieved_acceleration(std::size_t k) const noexcept {
    return lag_ ? achieved_[k] : outputs_[k].acceleration;
  }

  /// V(t) of Eq. 38 now: equal, bit for bit, to metrics().lyapunov(states(), obstacles()), but
  /// without its all-pairs work. UAV i's repulsive term only sums the obstacles the broadphase
  /// finds within d_omax of it (every other obstacle contributes exactly 0), the consensus and
  /// inter-UAV terms only its graph links (the controllers' links, ascending j); the order of
  /// every sum is lyapunov_terms()' (i ascending, then obstacles, then j ascending), so
  /// O(n log m + n k + edges). Without the broadphase (SimulatorOptions::broadphase false) it
  /// is metrics().lyapunov(). Uses a scratch buffer sized at set-up: not to be called
  /// concurrently on one Simulator; allocates nothing.
  LyapunovTerms<S> lyapunov() const noexcept {
    const Span<const AgentState<S>> states(states_.data(), states_.size());
    const Span<const Obstacle<S>> obstacles(obstacles_.data(), obstacles_.size());
    if (!grids_) return metrics_.lyapunov(states, obstacles);
    const S reach = sc_.controller.repulsive.d_max;  // [m]: A4's d_omax whatever the algorithm
    const auto for_links = [this](std::size_t i, const auto& f) {
      for (const Link<S>& link : controllers_[i].setup().links) {
        const std::size_t j = static_cast<std::size_t>(link.neighbour - 1);
        if (j != i && link.weight > S(0)) f(j, link.weight, link.expected_distance);
      }
    };
    const auto for_obstacles = [&](std::size_t i, const auto& f) {
      if (!std::isfinite(reach) || !detail::all_finite(states_[i].position)) {
        for (const Obstacle<S>& o : obstacles_) f(o);  // NaN terms, or an unbounded reach
        return;
      }
      lyapunov_ids_.clear();
      broadphase_.obstacles_near(states_[i].position, reach, lyapunov_ids_);
      for (std::uint32_t o : lyapunov_ids_) f(obstacles_[o]);
    };
    return detail::lyapunov_terms(
        states, Span<const Vec3<S>>(targets_.data(), targets_.size()),
        Span<const Vec3<S>>(offsets_.data(), offsets_.size()),
        Span<const Vec3<S>>(expected_velocity_.data(), expected_velocity_.size()), for_links,
        for_obstacles, sc_.controller);
  }

  /// True when the run should end: duration reached, or every UAV arrived (if so configured).
  bool finished() const noexcept {
    if (time_ + S(0.5) * sc_.dt >= sc_.duration) return true;
    return sc_.stop.when_all_arrived && stats_.all_arrived() &&
           time_ - stats_.last_arrival_time() + S(0.5) * sc_.dt >= sc_.stop.hold_time;
  }

 private:
  static constexpr std::size_t kUavChunk = 64;        // UAVs per parallel work item
  static constexpr std::size_t kObstacleChunk = 256;  // obstacles per parallel work item

  /// Per-thread buffers for one UAV's inputs (reused, sized at set-up).
  struct Scratch {
    std::vector<NeighbourMessage<S>> inbox;
    std::vector<SensedUav<S>> sensed;
    std::vector<Obstacle<S>> near_obstacles;
    std::vector<std::uint32_t> ids;
    std::vector<std::uint32_t> swept_ids;  ///< swept_contacts()' own obstacle query
    std::vector<std::uint32_t> candidates;  ///< a candidate list being built
  };

  /// The pool for steps with enough work to share (several UAV chunks, or many obstacles): below
  /// that, waking a second thread costs more than the step (docs/performance.md).
  template <class F>
  void run_chunks(std::size_t chunks, F&& f) noexcept {
    if (parallel_) {
      pool_->run(chunks, f);
    } else {
      for (std::size_t c = 0; c < chunks; ++c) f(c, 0u);
    }
  }

  static std::size_t chunk_end(std::size_t c, std::size_t size, std::size_t total) noexcept {
    const std::size_t end = (c + 1) * size;
    return end < total ? end : total;
  }

  /// The controls of every UAV and, in the same pass, the per-body proximity queries.
  void compute_controls() noexcept {
    if (grids_)
      // Columns as wide as the sensing range: a sensing query reads 3 x 3 columns; narrower ones
      // cost more in column overhead than they save in candidates (docs/performance.md).
      broadphase_.update_uavs(Span<const AgentState<S>>(states_.data(), states_.size()), range_);
    if (!ideal_links_) radio_.begin_step(steps_, time_);  // serial: is this a broadcast step?
    if (lists_) rebuild_lists_ = list_builds_ == 0 || lists_expired();
    // Per-obstacle nearest UAVs feed the formation metrics (each obstacle's closest approach,
    // collisions); without them the statistics need only the clearance, found per UAV.
    const std::size_t obstacle_chunks = per_obstacle_ ? obstacle_chunks_ : 0;
    run_chunks(uav_chunks_ + obstacle_chunks, [this](std::size_t c, unsigned worker) {
      if (c < uav_chunks_) {
        Scratch& w = scratch_[worker];
        const std::size_t end = chunk_end(c, kUavChunk, states_.size());
        close_chunks_[c].clear();
        swept_uav_chunks_[c].clear();
        swept_obstacle_chunks_[c].clear();
        if (rebuild_lists_) {
          uav_lists_.begin_chunk(c);
          obstacle_lists_.begin_chunk(c);
        }
        // With the broadphase, UAVs in the grid's spatial order: neighbouring UAVs read the same
        // grid columns and obstacles, so memory stays in cache (the random order of UAV ids made
        // obstacle queries cache-miss bound). Each UAV's result is the same in any
        // order; the close-pair lists are sorted after merging.
        const std::uint32_t* order = grids_ ? broadphase_.uav_order().data() : nullptr;
        for (std::size_t k = c * kUavChunk; k < end; ++k) {
          const std::size_t i = order ? order[k] : k;
          // In spatial order each UAV's controller (624 B for double) and its link list are a
          // cache miss apiece: fetch them a few UAVs ahead.
          if (order && k + 8 < end) prefetch_controller(order[k + 8]);
          if (order && k + 4 < end) prefetch_links(order[k + 4]);
          outputs_[i] = control(i, w, c);
        }
      } else if (grids_) {
        const std::size_t b = c - uav_chunks_;
        const std::size_t end = chunk_end(b, kObstacleChunk, obstacles_.size());
        inside_chunks_[b].clear();
        for (std::size_t o = b * kObstacleChunk; o < end; ++o) {
          // Since the last step every UAV moved at most max_speed dt and the obstacle at most
          // its speed dt: the last nearest distance plus that is a radius that holds the answer.
          Nearest<S>& nearest = proximity_.obstacle_nearest[o];
          const S hint = nearest.index >= 0 ? nearest.distance + S(1.01) * max_step_ +
                                                  obstacles_[o].speed() * sc_.dt
                                            : S(0);
          nearest = broadphase_.nearest_uav(obstacles_[o], static_cast<std::uint32_t>(o),
                                            inside_chunks_[b], hint);
        }
      }
    });
    if (rebuild_lists_) {  // the lists now hold for the bodies where they are
      for (std::size_t k = 0; k < moving_ids_.size(); ++k)
        obstacle_anchor_[k] = obstacles_[moving_ids_[k]].position;
      ++list_builds_;
      rebuild_lists_ = false;
    }
  }

  /// Whether some body may have moved far enough since the lists were built to make one of
  /// them miss a body within range: a UAV list holds while two UAVs together moved less than
  /// the UAV skin (2 max |x_i - anchor_i|), an obstacle list while a UAV and an obstacle did
  /// (max |x_i - anchor_i| + max |c_o - anchor_o|) less than the obstacle skin. The margin
  /// covers the rounding of those distances, which grows with the coordinates (in float at
  /// 1e7 m it exceeds any skin: then the lists are rebuilt at every step, still exact).
  bool lists_expired() const noexcept {
    S uav2 = S(0), magnitude = obstacle_magnitude_;
    for (std::size_t i = 0; i < states_.size(); ++i) {
      const Vec3<S>& x = states_[i].position;
      if (!detail::all_finite(x)) continue;  // senses nothing, and nobody senses it
      if (!detail::all_finite(anchor_[i])) return true;  // unlisted at the last build
      const S d2 = (x - anchor_[i]).squaredNorm();
      if (d2 > uav2) uav2 = d2;
      const S a = x.cwiseAbs().maxCoeff();
      if (a > magnitude) magnitude = a;
    }
    S obstacle2 = S(0);
    for (std::size_t k = 0; k < moving_ids_.size(); ++k) {
      const S d2 = (obstacles_[moving_ids_[k]].position - obstacle_anchor_[k]).squaredNorm();
      if (!std::isfinite(d2)) return true;
      if (d2 > obstacle2) obstacle2 = d2;
    }
    const S du = std::sqrt(uav2), dobst = std::sqrt(obstacle2);
    const auto margin = [&](S skin, S radius) {
      return S(1e-6) * skin +
             S(64) * std::numeric_limits<S>::epsilon() * (magnitude + radius + skin);
    };
    return !(S(2) * du <= uav_skin_ - margin(uav_skin_, range_)) ||
           !(du + dobst <= obstacle_skin_ - margin(obstacle_skin_, reach_));
  }

  void prefetch_controller(std::size_t i) const noexcept {
    const char* p = reinterpret_cast<const char*>(&controllers_[i]);
    for (std::size_t b = 0; b < sizeof(SimController<S, Distance>); b += 64)
      IAPF_PREFETCH(p + b);
    IAPF_PREFETCH(&states_[i]);
  }
  void prefetch_links(std::size_t i) const noexcept {
    for (std::size_t e = link_start_[i]; e < link_start_[i + 1]; ++e) {
      const std::size_t j = link_neighbour_[e];
      IAPF_PREFETCH(&states_[j]);
      IAPF_PREFETCH(&offsets_[j]);
      IAPF_PREFETCH(&expected_velocity_[j]);
    }
  }

  /// UAV i's control input, assembled as on board, and its Controller's step.
  ControlOutput<S> control(std::size_t i, Scratch& w, std::size_t chunk) noexcept {
    const SimController<S, Distance>& ctl = controllers_[i];
    const Vec3<S>& xi = states_[i].position;
    w.inbox.clear();
    const std::size_t first_link = link_start_[i], links = link_start_[i + 1] - first_link;
    for (std::size_t k = 0; k < links; ++k) {
      const std::size_t j = link_neighbour_[first_link + k];
      NeighbourMessage<S> m;
      m.sender = static_cast<int>(j) + 1;
      if (ideal_links_) {
        m.stamp = time_;  // assumption 2: no delay, no loss
        m.state = self_view(j);
      } else {  // this link's radio: send this step's broadcast, deliver what has arrived
        const std::size_t e = first_link + k;
        radio_.update(e, i + 1, j + 1, xi, states_[j].position, [&] { return self_view(j); });
        const typename LinkModel<S>::Held* h = radio_.held(e);
        if (!h) continue;  // nothing delivered on this link yet
        m.stamp = h->stamp;
        m.state = h->state;
      }
      m.formation_offset = offsets_[j];
      m.expected_velocity = expected_velocity_[j];
      w.inbox.push_back(m);  // within reserved capacity: no allocation
    }
    w.sensed.clear();
    const auto sensed = [&](std::size_t j) -> SensedUav<S> {
      if (!noise_)
        return {static_cast<int>(j) + 1, states_[j].position, states_[j].velocity, true};
      return {static_cast<int>(j) + 1,
              sensed_position(states_[j].position, sc_.sensing_noise, i + 1, j + 1, steps_),
              sensed_velocity(states_[j].velocity, sc_.sensing_noise, i + 1, j + 1, steps_), true};
    };
    const auto sense = [&](std::size_t j) {
      if (j != i && (states_[j].position - xi).norm() <= range_) w.sensed.push_back(sensed(j));
    };
    ControlInput<S> in;
    if (grids_) {
      // The sensed set, and this UAV's part of the run metrics' proximity: from its candidate
      // list, or one grid pass when it has none.
      const Span<const AgentState<S>> all(states_.data(), states_.size());
      if (rebuild_lists_) build_lists(i, w, chunk);
      w.ids.clear();
      proximity_.uav_nearest[i] =
          lists_ && uav_lists_.listed(i)
              ? broadphase_.sense_listed(all, i, range_, sc_.safety_distance, uav_lists_.list(i),
                                         w.ids, close_chunks_[chunk])
              : broadphase_.sense(all, i, range_, sc_.safety_distance, w.ids,
                                  close_chunks_[chunk]);
      for (std::uint32_t j : w.ids) w.sensed.push_back(sensed(j));
      w.ids.clear();
      if (lists_ && obstacle_lists_.listed(i)) {
        // Exactly the grid query's set (its box test on a superset of its candidates): the
        // robust law's link blocking reads every obstacle it is handed, not only those in range.
        const S r2 = reach_squared(xi);
        for (const std::uint32_t o : obstacle_lists_.list(i))
          if (obstacle_boxes_[o].squared_distance(xi) <= r2) w.ids.push_back(o);
      } else {
        broadphase_.obstacles_near(xi, reach_, w.ids);
      }
      if (steps_ > 0) swept_contacts(i, w, chunk);  // reads w.ids: before it is reused below
      w.near_obstacles.clear();
      for (std::uint32_t o : w.ids) w.near_obstacles.push_back(obstacles_[o]);
      in.obstacles = Span<const Obstacle<S>>(w.near_obstacles.data(), w.near_obstacles.size());
      if (!per_obstacle_) {  // this UAV's clearance, from last step's plus the largest motion
        Nearest<S>& nearest = uav_obstacle_nearest_[i];
        const S hint = nearest.index >= 0
                           ? nearest.distance + S(1.01) * (max_step_ + max_obstacle_step_)
                           : S(0);
        nearest = broadphase_.nearest_obstacle(
            xi, Span<const Obstacle<S>>(obstacles_.data(), obstacles_.size()), hint, w.ids);
      }
    } else {
      for (std::size_t j = 0; j < states_.size(); ++j) sense(j);
      // What the UAV senses: the obstacles within the law's reach, by the grid query's own box
      // test. Handing it every obstacle instead changed the robust law (its link blocking reads
      // each obstacle it is given), so all pairs and the grids disagreed for it.
      w.near_obstacles.clear();
      const S r2 = reach_squared(xi);
      for (std::size_t o = 0; o < obstacles_.size(); ++o)
        if (obstacle_boxes_[o].squared_distance(xi) <= r2)
          w.near_obstacles.push_back(obstacles_[o]);
      in.obstacles = Span<const Obstacle<S>>(w.near_obstacles.data(), w.near_obstacles.size());
      if (steps_ > 0) swept_contacts(i, w, chunk);
    }
    in.time = time_;
    in.self = self_view(i);
    in.messages = Span<const NeighbourMessage<S>>(w.inbox.data(), w.inbox.size());
    in.sensed_uavs = Span<const SensedUav<S>>(w.sensed.data(), w.sensed.size());
    return ctl.step(in, memory_[i]);  // UAV i's memory: only its own step touches it
  }

  /// The squared radius of Broadphase::obstacles_near(x, reach_): an obstacle whose box is
  /// within it is handed to the controller, whichever path found it.
  S reach_squared(const Vec3<S>& x) const noexcept {
    const S r = reach_ + detail::query_slack(reach_, x.cwiseAbs().maxCoeff());
    return r * r;
  }

  /// UAV i's candidate lists from the grids, within range + skin and reach + skin of it now.
  void build_lists(std::size_t i, Scratch& w, std::size_t chunk) noexcept {
    const Vec3<S>& x = states_[i].position;
    anchor_[i] = x;
    if (!detail::all_finite(x)) {
      uav_lists_.drop(i);
      obstacle_lists_.drop(i);
      return;
    }
    w.candidates.clear();
    broadphase_.uavs_within(Span<const AgentState<S>>(states_.data(), states_.size()), i,
                            range_ + uav_skin_, w.candidates);
    uav_lists_.store(chunk, i, w.candidates.data(), w.candidates.size());
    w.candidates.clear();
    broadphase_.obstacles_near(x, reach_ + obstacle_skin_, w.candidates);
    obstacle_lists_.store(chunk, i, w.candidates.data(), w.candidates.size());
  }

  /// UAV i's contacts over the step that just ended that the samples cannot see (swept.hpp):
  /// closer than the safety distance to a UAV j > i, or inside an obstacle, between two samples
  /// at which it was clear. The candidates are the bodies that can be within one step's relative
  /// motion at the end of it: the control pass's lists when they reach that far (w.ids: the
  /// obstacles within reach_, w.sensed: the UAVs within range_, both around x_i now), else a
  /// query of their own; every body without the broadphase.
  void swept_contacts(std::size_t i, Scratch& w, std::size_t chunk) noexcept {
    const Vec3<S>& p1 = states_[i].position;
    if (!detail::all_finite(p1)) return;
    const S safety = sc_.safety_distance;
    // The obstacle candidates: every body whose surface can be within one step's relative motion
    // of x_i now.
    const std::uint32_t* ids = nullptr;
    std::size_t count = obstacles_.size();
    if (grids_) {
      if (reach_ < swept_obstacle_radius_) {
        w.swept_ids.clear();
        broadphase_.obstacles_near(p1, swept_obstacle_radius_, w.swept_ids);
        ids = w.swept_ids.data();
        count = w.swept_ids.size();
      } else {
        ids = w.ids.data();
        count = w.ids.size();
      }
      // Most UAVs touch nothing: decide that from x_i now, without the previous position (a
      // cache miss per UAV, as the UAVs are visited in spatial order), by the nearest UAV
      // (sense() just found it) and each candidate's box against the step's reach.
      bool near = safety > S(0) && proximity_.uav_nearest[i].index >= 0 &&
                  proximity_.uav_nearest[i].distance < swept_uav_radius_;
      for (std::size_t k = 0; k < count && !near; ++k) {
        const std::size_t o = ids[k];
        const S r = S(1.01) * max_step_ + (moving_[o] ? S(1.01) * max_obstacle_step_ : S(0));
        near = obstacle_boxes_[o].squared_distance(p1) <= r * r;
      }
      if (!near) return;
    }
    const Vec3<S>& p0 = next_[i].position;  // after the swap: the previous step's state
    if (!detail::all_finite(p0)) return;
    const S t1 = time_, t0 = static_cast<S>(steps_ - 1) * sc_.dt;
    Box3<S> path;
    path.extend(p0);
    path.extend(p1);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t o = ids ? ids[k] : k;
      // The cull on the current body first: in its frame the path stays within its step of the
      // UAV's own path. Only then the track (10^4 tracks read at random are slow).
      const S grow = moving_[o] ? S(1.01) * max_obstacle_step_ : S(0);
      if (!(path.inflated(grow).squared_distance(obstacle_boxes_[o]) <= S(0))) continue;
      const std::optional<Approach<S>> a = swept_clearance(sc_.obstacles[o], t0, t1, p0, p1, S(0));
      if (a && a->start > S(0) && a->end > S(0) && a->distance <= S(0))
        swept_obstacle_chunks_[chunk].push_back({static_cast<std::uint32_t>(i),
                                                 static_cast<std::uint32_t>(o), a->distance,
                                                 t0 + a->fraction * sc_.dt});
    }
    if (!(safety > S(0))) return;
    const S own_step = (p1 - p0).norm();
    const S reach = safety + own_step + S(1.01) * max_step_;
    const S reach2 = reach * reach;
    const auto uav = [&](std::size_t j) {
      if (j <= i) return;
      const Vec3<S> d1 = p1 - states_[j].position;
      // The pair's relative motion is at most own_step + max_step_: farther apart cannot touch.
      if (!(d1.squaredNorm() < reach2)) return;
      const Approach<S> a = closest_approach(Vec3<S>(p0 - next_[j].position), d1);
      if (a.start >= safety && a.end >= safety && a.distance < safety)
        swept_uav_chunks_[chunk].push_back({static_cast<std::uint32_t>(i),
                                            static_cast<std::uint32_t>(j), a.distance,
                                            t0 + a.fraction * sc_.dt});
    };
    if (!grids_) {
      for (std::size_t j = i + 1; j < states_.size(); ++j) uav(j);
    } else if (range_ >= swept_uav_radius_) {
      for (const SensedUav<S>& u : w.sensed) uav(static_cast<std::size_t>(u.id - 1));
    } else {
      const S r = swept_uav_radius_ + detail::query_slack(swept_uav_radius_,
                                                          p1.cwiseAbs().maxCoeff());
      broadphase_.grid().for_each_near(Box3<S>{p1, p1}, r,
                                       [&](std::size_t j, const Vec3<S>&) { uav(j); });
    }
  }

  /// What UAV k (0-based) senses of itself now: its state, or with sensing noise its noisy view
  /// (also what it broadcasts).
  AgentState<S> self_view(std::size_t k) const noexcept {
    if (!noise_) return states_[k];
    return sensed_self(states_[k], sc_.sensing_noise, k + 1, steps_);
  }

  void observe() noexcept {
    const Span<const AgentState<S>> states(states_.data(), states_.size());
    const Span<const Vec3<S>> targets(targets_.data(), targets_.size());
    const Span<const Obstacle<S>> obstacles(obstacles_.data(), obstacles_.size());
    if (grids_) {  // per-body results from compute_controls(), merged in order
      proximity_.close_pairs.clear();
      for (const auto& c : close_chunks_)
        proximity_.close_pairs.insert(proximity_.close_pairs.end(), c.begin(), c.end());
      std::sort(proximity_.close_pairs.begin(), proximity_.close_pairs.end());  // UAV order
      proximity_.inside_pairs.clear();
      for (const auto& c : inside_chunks_)
        proximity_.inside_pairs.insert(proximity_.inside_pairs.end(), c.begin(), c.end());
      detail::reduce_proximity(proximity_);
      if (!per_obstacle_) reduce_uav_clearance();
    } else {
      all_pairs_proximity(states, obstacles, sc_.safety_distance, proximity_);
    }
    if (sc_.metrics.enabled) metrics_.observe(time_, states, proximity_);
    stats_.observe(time_, states, targets, proximity_.separation, proximity_.clearance);
    if (steps_ > 0) {  // the contacts between the last two samples, in (uav, other) order
      swept_uav_.clear();
      swept_obstacle_.clear();
      for (const auto& c : swept_uav_chunks_)
        swept_uav_.insert(swept_uav_.end(), c.begin(), c.end());
      for (const auto& c : swept_obstacle_chunks_)
        swept_obstacle_.insert(swept_obstacle_.end(), c.begin(), c.end());
      const auto by_pair = [](const SweptContact& a, const SweptContact& b) {
        return a.uav != b.uav ? a.uav < b.uav : a.other < b.other;
      };
      std::sort(swept_uav_.begin(), swept_uav_.end(), by_pair);
      std::sort(swept_obstacle_.begin(), swept_obstacle_.end(), by_pair);
      stats_.observe_between(Span<const SweptContact>(swept_uav_.data(), swept_uav_.size()),
                             Span<const SweptContact>(swept_obstacle_.data(),
                                                      swept_obstacle_.size()));
    }
    for (std::size_t k = 0; k < outputs_.size(); ++k) commands_[k] = outputs_[k].acceleration;
    stats_.observe_controls(time_, Span<const Vec3<S>>(commands_.data(), commands_.size()),
                            acceleration_limit_, sc_.dt);
  }

  /// Clearance from the per-UAV nearest obstacles, with the all-pairs scan's tie-break (smallest
  /// UAV id, then smallest obstacle index).
  void reduce_uav_clearance() noexcept {
    proximity_.clearance = Clearance<S>();
    for (std::size_t i = 0; i < uav_obstacle_nearest_.size(); ++i) {
      const Nearest<S>& nb = uav_obstacle_nearest_[i];
      if (nb.index < 0) continue;
      const Clearance<S>& c = proximity_.clearance;
      // Strictly smaller only: UAVs in increasing order, so ties keep the smallest UAV id, and
      // each UAV's nearest already has the smallest obstacle index among its ties.
      if (nb.distance < c.distance)
        proximity_.clearance = {nb.distance, static_cast<int>(i) + 1, nb.index};
    }
  }

  Scenario<S> sc_;
  SimulatorOptions options_;
  bool grids_ = true;  ///< the broadphase is used: options_.broadphase and enough bodies
  bool lists_ = false;  ///< candidate lists in use (SimulatorOptions::candidate_lists)
  bool rebuild_lists_ = false;  ///< this step's control pass rebuilds them
  std::size_t list_builds_ = 0;
  S uav_skin_ = S(0), obstacle_skin_ = S(0);  ///< [m]
  S obstacle_magnitude_ = S(0);  ///< [m] the largest coordinate of an obstacle's box, any time
  CandidateLists uav_lists_, obstacle_lists_;
  std::vector<Vec3<S>> anchor_;           ///< each UAV's position at the last build
  std::vector<Vec3<S>> obstacle_anchor_;  ///< each moving obstacle's (moving_ids_ order)
  std::vector<SimController<S, Distance>> controllers_;
  std::vector<AgentState<S>> states_, next_;
  std::vector<EscapeMemory<S>> memory_;  ///< the robust algorithm's, one per UAV
  std::vector<Vec3<S>> targets_, offsets_, expected_velocity_;
  std::vector<ControlOutput<S>> outputs_;
  std::vector<Obstacle<S>> obstacles_;
  /// bounding_box(obstacles_[o]), kept with them: the reach and swept-contact culls read a box
  /// per UAV and candidate, and a small scene's all-pairs pass reads every obstacle's (perf).
  std::vector<Box3<S>> obstacle_boxes_;
  std::vector<char> moving_;
  std::vector<std::uint32_t> moving_ids_;  ///< indices of the moving obstacles, increasing
  std::size_t moving_chunks_ = 0;
  S reach_ = S(0), range_ = S(0), max_step_ = S(0);
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Scratch> scratch_;
  std::size_t uav_chunks_ = 0, obstacle_chunks_ = 0;
  bool parallel_ = false;  ///< worth dispatching to the pool (see run_chunks)
  /// Broadphase and metrics on: per-obstacle nearest UAVs; else per-UAV nearest obstacles.
  bool per_obstacle_ = true;
  std::vector<Nearest<S>> uav_obstacle_nearest_;
  S max_obstacle_step_ = S(0);
  std::vector<std::vector<IndexPair>> close_chunks_, inside_chunks_;
  using SweptContact = typename RunStatistics<S>::SweptContact;
  /// Per UAV chunk: the contacts between samples (swept_contacts()), and their merge.
  std::vector<std::vector<SweptContact>> swept_uav_chunks_, swept_obstacle_chunks_;
  std::vector<SweptContact> swept_uav_, swept_obstacle_;
  S swept_obstacle_radius_ = S(0), swept_uav_radius_ = S(0);
  Broadphase<S> broadphase_;
  Proximity<S> proximity_;
  mutable std::vector<std::uint32_t> lyapunov_ids_;  ///< lyapunov()'s candidate obstacles
  RunStatistics<S> stats_;
  std::vector<Vec3<S>> commands_;  ///< the outputs' accelerations, for stats_
  S acceleration_limit_ = S(0);
  FormationMetrics<S> metrics_;
  std::size_t steps_ = 0;
  S time_ = S(0);
  bool ideal_links_ = true;  ///< communication.ideal(): every message at once (assumption 2)
  bool noise_ = false;       ///< sensing_noise.enabled()
  bool lag_ = false;         ///< dynamics.acceleration_lag > 0
  std::vector<std::size_t> link_start_;  ///< n + 1: UAV i's links are [start[i], start[i + 1])
  std::vector<std::uint32_t> link_neighbour_;  ///< link e's neighbour (0-based), setup order
  LinkModel<S> radio_;
  std::vector<Vec3<S>> achieved_;  ///< the lag's state per UAV (empty without a lag)
};

}  // namespace iapf
