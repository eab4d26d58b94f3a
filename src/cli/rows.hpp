// The rows of trajectories.csv, obstacles.csv, metrics.csv and pairs.csv (columns and units:
// csv_writer.hpp), written into any sink: the CLI's CsvFile, or the Python module's columns
// (python/src/bindings.cpp). One definition of every column, so that both give the same table.
//
// A Sink has field(double), field(long long), field(std::string_view), empty_field() and
// end_row(). Each table's columns are listed with their kind: the Python module makes a float64,
// int64 or str column of each.
#pragma once

#include <array>
#include <cstddef>
#include <iapf/sim/simulator.hpp>
#include <string>
#include <string_view>

#include "fcl_backend.hpp"

namespace iapf::cli {

enum class ColumnKind { real, integer, text };

struct Column {
  const char* name;
  ColumnKind kind;
};

/// Which UAV pairs pairs.csv gets a row for at every recorded time (--pairs).
enum class PairsMode {
  all,        ///< every pair a < b: n(n-1)/2 rows
  linked,     ///< only the graph edges (a_ab > 0 or a_ba > 0), FormationMetrics::edges()
  none,       ///< no rows (the file keeps its header)
  automatic,  ///< all with at most kAutoAllPairs UAVs, else linked
};

/// The largest swarm for which PairsMode::automatic writes every pair.
constexpr std::size_t kAutoAllPairs = 16;

/// Parses "all", "linked", "none" or "auto". false: not one of them.
bool parse_pairs_mode(const std::string& text, PairsMode& mode) noexcept;
/// PairsMode::automatic resolved for n UAVs (the others unchanged).
PairsMode resolve(PairsMode mode, std::size_t n) noexcept;

namespace columns {
constexpr ColumnKind R = ColumnKind::real, I = ColumnKind::integer, T = ColumnKind::text;
inline constexpr std::array<Column, 14> trajectories = {{
    {"t", R}, {"uav", I}, {"x", R}, {"y", R}, {"z", R}, {"vx", R}, {"vy", R}, {"vz", R},
    {"ux", R}, {"uy", R}, {"uz", R}, {"speed", R}, {"dist_to_target", R}, {"barrier", I}}};
inline constexpr std::array<Column, 11> obstacles = {{
    {"t", R}, {"obstacle", I}, {"type", T}, {"x", R}, {"y", R}, {"z", R}, {"vx", R}, {"vy", R},
    {"vz", R}, {"radius", R}, {"height", R}}};
inline constexpr std::array<Column, 10> metrics = {{
    {"t", R}, {"max_formation_error", R}, {"max_velocity_error", R}, {"min_separation", R},
    {"min_clearance", R}, {"lyapunov", R}, {"lyapunov_kinetic", R}, {"lyapunov_consensus", R},
    {"lyapunov_repulsive", R}, {"lyapunov_inter_uav", R}}};
inline constexpr std::array<Column, 10> pairs = {{
    {"t", R}, {"uav_a", I}, {"uav_b", I}, {"linked", I}, {"distance", R},
    {"expected_distance", R}, {"height_difference", R}, {"expected_height_difference", R},
    {"formation_error", R}, {"velocity_error", R}}};
}  // namespace columns

/// "t,uav,x,...": a table's header line.
template <std::size_t N>
std::string header(const std::array<Column, N>& cols) {
  std::string s;
  for (const Column& c : cols) {
    if (!s.empty()) s += ',';
    s += c.name;
  }
  return s;
}

/// One row per UAV: its state, control input and distance to the target now.
template <class Sink>
void trajectory_rows(const Sim& sim, Sink& f) {
  const double t = sim.time();
  const auto& states = sim.states();
  const auto& outputs = sim.outputs();
  const auto& uavs = sim.scenario().uavs;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const AgentState<double>& s = states[k];
    const ControlOutput<double>& u = outputs[k];
    f.field(t);
    f.field(static_cast<long long>(k + 1));
    for (int i = 0; i < 3; ++i) f.field(s.position[i]);
    for (int i = 0; i < 3; ++i) f.field(s.velocity[i]);
    for (int i = 0; i < 3; ++i) f.field(u.acceleration[i]);
    f.field(s.velocity.norm());
    f.field((s.position - uavs[k].target).norm());
    f.field(static_cast<long long>(u.barrier ? 1 : 0));
    f.end_row();
  }
}

/// One row per obstacle: every obstacle when `first` (t = 0), else the moving ones only.
template <class Sink>
void obstacle_rows(const Sim& sim, bool first, Sink& f) {
  const double t = sim.time();
  const auto& tracks = sim.scenario().obstacles;
  const auto& now = sim.obstacles();
  for (std::size_t o = 0; o < now.size(); ++o) {
    if (!first && !tracks[o].moving) continue;
    const Obstacle<double>& b = now[o];
    f.field(t);
    f.field(static_cast<long long>(o));
    f.field(std::string_view(to_string(b.shape)));
    for (int i = 0; i < 3; ++i) f.field(b.position[i]);
    for (int i = 0; i < 3; ++i) f.field(b.velocity[i]);
    f.field(b.radius);
    if (b.shape == ObstacleShape::cylinder)
      f.field(b.height);
    else
      f.empty_field();
    f.end_row();
  }
}

/// One row: the formation metrics and V(t) now, without all-pairs scans (the simulator's
/// proximity and broadphase; equal, bit for bit, to fm.instant(st, obstacles) and
/// fm.lyapunov(st, obstacles): tests/sim/test_simulator.cpp).
template <class Sink>
void metrics_row(const Sim& sim, Sink& f) {
  const FormationMetrics<double>& fm = sim.metrics();
  const auto& states = sim.states();
  const Span<const AgentState<double>> st(states.data(), states.size());
  const InstantMetrics<double> im = fm.instant(st, sim.proximity());
  const LyapunovTerms<double> v = sim.lyapunov();
  f.field(sim.time());
  f.field(im.max_formation_error);
  f.field(im.max_velocity_error);
  f.field(im.separation.distance);
  f.field(im.clearance.distance);
  f.field(v.total());
  f.field(v.kinetic);
  f.field(v.consensus);
  f.field(v.repulsive);
  f.field(v.inter_uav);
  f.end_row();
}

/// One row per UAV pair of the mode (resolved against the run's UAV count).
template <class Sink>
void pair_rows(const Sim& sim, PairsMode mode, Sink& f) {
  const double t = sim.time();
  const FormationMetrics<double>& fm = sim.metrics();
  const auto& states = sim.states();
  const Span<const AgentState<double>> st(states.data(), states.size());
  const auto row = [&](std::size_t a, std::size_t b) {
    const PairMetrics<double> p = fm.pair(a, b, st);
    f.field(t);
    f.field(static_cast<long long>(p.uav_a));
    f.field(static_cast<long long>(p.uav_b));
    f.field(static_cast<long long>(p.linked ? 1 : 0));
    f.field(p.distance);
    f.field(p.expected_distance);
    f.field(p.height_difference);
    f.field(p.expected_height_difference);
    f.field(p.formation_error);
    f.field(p.velocity_error);
    f.end_row();
  };
  switch (resolve(mode, states.size())) {
    case PairsMode::all:
      for (std::size_t a = 0; a < states.size(); ++a)
        for (std::size_t b = a + 1; b < states.size(); ++b) row(a, b);
      break;
    case PairsMode::linked:  // the same rows as `all` with linked = 1, in the same order
      for (const IndexPair& e : fm.edges())
        if (e.second < states.size()) row(e.first, e.second);
      break;
    case PairsMode::none:
    case PairsMode::automatic:  // resolved above
      break;
  }
}

/// Steps between recorded rows: round(record_interval / dt), at least 1 (0: every step).
/// `exact` is false when record_interval is not a multiple of dt (the CLI notes it).
std::size_t record_every(const Scenario<double>& sc, bool* exact = nullptr) noexcept;

/// The run loop of iapf_sim and of the Python module: records at t = 0, every `every` steps and
/// at the final step; stops early when `keep_going()` turns false (a signal, a write failure).
/// `after_step()` runs after every step (progress). Returns false when stopped early.
template <class Record, class KeepGoing, class AfterStep>
bool run_recorded(Sim& sim, std::size_t every, Record&& record,
                  KeepGoing&& keep_going, AfterStep&& after_step) {
  if (!keep_going()) return false;
  record();
  std::size_t since_record = 0;
  while (!sim.finished()) {
    if (!keep_going()) return false;
    sim.step();
    if (++since_record >= every) {
      record();
      since_record = 0;
    }
    after_step();
  }
  if (!keep_going()) return false;
  if (since_record > 0) record();
  return true;
}

}  // namespace iapf::cli
