// Steps every UAV of a scenario with the same per-UAV Controller, exactly as each UAV would run it
// on board: from its own state, the time-stamped messages of its graph neighbours, the UAVs within
// sensing range and the obstacles. Synchronous update: all controls of a step are computed from the
// same snapshot, then every UAV is integrated (Eq. 2). No I/O; recording is the caller's.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "iapf/controller.hpp"
#include "iapf/dynamics.hpp"
#include "iapf/metrics.hpp"
#include "iapf/scenario.hpp"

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

template <class S>
class Simulator {
 public:
  /// Validates the scenario (throws ScenarioError listing every problem) and sets up one
  /// Controller per UAV. All buffers are sized here: step() allocates nothing.
  explicit Simulator(Scenario<S> scenario) : sc_(std::move(scenario)) {
    ConfigIssues issues = validate(sc_);
    if (!issues.empty()) throw ScenarioError(std::move(issues));
    const std::size_t n = sc_.size();
    controllers_.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
      controllers_.emplace_back(sc_.controller, make_setup(sc_, k));
    states_.resize(n);
    targets_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      states_[k] = sc_.uavs[k].start;
      targets_[k] = sc_.uavs[k].target;
    }
    next_.resize(n);
    outputs_.resize(n);
    inboxes_.resize(n);
    sensed_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      inboxes_[k].reserve(controllers_[k].setup().links.size());
      sensed_[k].reserve(n);
    }
    obstacles_.resize(sc_.obstacles.size());
    update_obstacles();
    stats_ = RunStatistics<S>(n, sc_.stop.arrival_tolerance, sc_.stop.arrival_speed);
    metrics_ = FormationMetrics<S>(sc_);
    compute_controls();
    observe();
  }

  /// Advances one dt: integrates the controls computed for the current state, then computes the
  /// controls for the new state (so states(), outputs() and obstacles() always belong together).
  void step() noexcept {
    for (std::size_t k = 0; k < states_.size(); ++k)
      next_[k] = integrate(states_[k], outputs_[k].acceleration, sc_.dt, sc_.dynamics);
    states_.swap(next_);
    ++steps_;
    time_ = static_cast<S>(steps_) * sc_.dt;  // no drift from repeated addition
    update_obstacles();
    compute_controls();
    observe();
  }

  S time() const noexcept { return time_; }
  std::size_t step_count() const noexcept { return steps_; }
  const Scenario<S>& scenario() const noexcept { return sc_; }
  const std::vector<AgentState<S>>& states() const noexcept { return states_; }
  const std::vector<ControlOutput<S>>& outputs() const noexcept { return outputs_; }
  /// Obstacles at the current time (moving ones at their current position and velocity).
  const std::vector<Obstacle<S>>& obstacles() const noexcept { return obstacles_; }
  const RunStatistics<S>& statistics() const noexcept { return stats_; }
  /// Streaming run metrics (docs/metrics.md), observed at every step unless
  /// scenario().metrics.enabled is false (then only its per-instant functions are meaningful).
  const FormationMetrics<S>& metrics() const noexcept { return metrics_; }
  const Controller<S>& controller(std::size_t k) const noexcept { return controllers_[k]; }

  /// True when the run should end: duration reached, or every UAV arrived (if so configured).
  bool finished() const noexcept {
    if (time_ + S(0.5) * sc_.dt >= sc_.duration) return true;
    return sc_.stop.when_all_arrived && stats_.all_arrived() &&
           time_ - stats_.last_arrival_time() + S(0.5) * sc_.dt >= sc_.stop.hold_time;
  }

 private:
  void update_obstacles() noexcept {
    for (std::size_t o = 0; o < obstacles_.size(); ++o) obstacles_[o] = sc_.obstacles[o].at(time_);
  }

  void compute_controls() noexcept {
    const std::size_t n = states_.size();
    const S range = sc_.effective_sensing_range();
    for (std::size_t i = 0; i < n; ++i) {
      const Controller<S>& ctl = controllers_[i];
      auto& inbox = inboxes_[i];
      inbox.clear();
      for (const Link<S>& l : ctl.setup().links) {
        const std::size_t j = static_cast<std::size_t>(l.neighbour - 1);
        NeighbourMessage<S> m;
        m.sender = l.neighbour;
        m.stamp = time_;  // assumption 2: no delay, no loss
        m.state = states_[j];
        m.formation_offset = sc_.uavs[j].formation_offset;
        m.expected_velocity = sc_.uavs[j].expected_velocity;
        inbox.push_back(m);  // within reserved capacity: no allocation
      }
      auto& sensed = sensed_[i];
      sensed.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && (states_[j].position - states_[i].position).norm() <= range)
          sensed.push_back({static_cast<int>(j) + 1, states_[j].position});
      ControlInput<S> in;
      in.time = time_;
      in.self = states_[i];
      in.messages = Span<const NeighbourMessage<S>>(inbox.data(), inbox.size());
      in.sensed_uavs = Span<const SensedUav<S>>(sensed.data(), sensed.size());
      in.obstacles = Span<const Obstacle<S>>(obstacles_.data(), obstacles_.size());
      outputs_[i] = ctl.step(in);
    }
  }

  void observe() noexcept {
    const Span<const AgentState<S>> states(states_.data(), states_.size());
    const Span<const Vec3<S>> targets(targets_.data(), targets_.size());
    const Span<const Obstacle<S>> obstacles(obstacles_.data(), obstacles_.size());
    if (sc_.metrics.enabled) {  // one O(n^2 + n m) scan serves both accumulators
      metrics_.observe(time_, states, obstacles);
      stats_.observe(time_, states, targets, metrics_.current().separation,
                     metrics_.current().clearance);
    } else {
      stats_.observe(time_, states, targets, obstacles);
    }
  }

  Scenario<S> sc_;
  std::vector<Controller<S>> controllers_;
  std::vector<AgentState<S>> states_, next_;
  std::vector<Vec3<S>> targets_;
  std::vector<ControlOutput<S>> outputs_;
  std::vector<std::vector<NeighbourMessage<S>>> inboxes_;
  std::vector<std::vector<SensedUav<S>>> sensed_;
  std::vector<Obstacle<S>> obstacles_;
  RunStatistics<S> stats_;
  FormationMetrics<S> metrics_;
  std::size_t steps_ = 0;
  S time_ = S(0);
};

}  // namespace iapf
