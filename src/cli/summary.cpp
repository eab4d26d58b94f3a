#include "summary.hpp"

#include <optional>
#include <string>

#include "recorder.hpp"
#include "text.hpp"

namespace iapf::cli {

namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string stop_reason(const Sim& sim) {
  const Scenario<double>& sc = sim.scenario();
  if (stopped_by_duration(sim)) return "time.duration reached";
  if (sc.stop.hold_time > 0)
    return "all UAVs arrived and stayed " + fmt("%.6g", sc.stop.hold_time) + " s";
  return "all UAVs arrived";
}

std::string at_time(const std::optional<double>& t) {
  return t ? "t = " + fmt("%.6g", *t) + " s" : "-";
}

std::string episodes(const EpisodeCount<double>& e) {
  if (e.count == 0) return "none";
  return std::to_string(e.count) + (e.count == 1 ? " episode" : " episodes") + ", first at " +
         at_time(e.first_time);
}

void print_metrics(std::FILE* out, const Sim& sim) {
  const Scenario<double>& sc = sim.scenario();
  const FormationMetrics<double>& fm = sim.metrics();
  const MetricParams<double>& p = sc.metrics;
  std::fprintf(out, "collisions      UAV-UAV (closer than %.6g m): %s; UAV-obstacle: %s\n",
               sc.safety_distance, episodes(fm.uav_uav_collisions()).c_str(),
               episodes(fm.uav_obstacle_collisions()).c_str());
  if (!sc.obstacles.empty()) {
    std::fprintf(out, "per obstacle    min clearance [m]\n");
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      const ObstacleClearance<double>& c = fm.obstacle_clearance(o);
      const std::string name = "obstacles[" + std::to_string(o) + "] " +
                               to_string(sc.obstacles[o].body.shape) +
                               (sc.obstacles[o].moving ? " (moving)" : "");
      std::fprintf(out, "  %-30s %-10s UAV %d at t = %.6g s\n", name.c_str(),
                   fmt("%.6g", c.distance).c_str(), c.uav, c.time);
    }
  }
  const std::optional<double> enc = fm.last_obstacle_encounter();
  if (sc.obstacles.empty())
    std::fprintf(out, "last encounter  n/a (no obstacles)\n");
  else if (enc)
    std::fprintf(out,
                 "last encounter  t = %.6g s (last time a UAV was within %.6g m of an obstacle)\n",
                 *enc, fm.encounter_distance());
  else
    std::fprintf(out, "last encounter  none (no UAV came within %.6g m of an obstacle)\n",
                 fm.encounter_distance());
  const RecoveryTime<double> r = fm.formation_recovery();
  if (r.time)
    std::fprintf(
        out, "formation       recovered at t = %.6g s%s (max edge error <= %.6g m to the end)\n",
        *r.time,
        r.after_encounter
            ? (", " + fmt("%.6g", *r.after_encounter) + " s after the last encounter").c_str()
            : "",
        p.formation_tolerance);
  else
    std::fprintf(
        out, "formation       not recovered (max edge error <= %.6g m for the last %.6g s: no)\n",
        p.formation_tolerance, p.hold_time);
  const std::optional<double> vc = fm.velocity_consensus_time();
  if (vc)
    std::fprintf(
        out, "velocity        consensus from t = %.6g s (max edge error <= %.6g m/s to the end)\n",
        *vc, p.velocity_tolerance);
  else
    std::fprintf(
        out, "velocity        no consensus (max edge error <= %.6g m/s for the last %.6g s: no)\n",
        p.velocity_tolerance, p.hold_time);
}

}  // namespace

bool stopped_by_duration(const Sim& sim) {
  const Scenario<double>& sc = sim.scenario();
  return sim.time() + 0.5 * sc.dt >= sc.duration;
}

std::vector<std::string> check_failures(const Sim& sim) {
  std::vector<std::string> out;
  const Scenario<double>& sc = sim.scenario();
  const RunStatistics<double>& st = sim.statistics();
  for (std::size_t k = 0; k < sc.size(); ++k)
    if (st.arrival_time(k) < 0) out.push_back("UAV " + std::to_string(k + 1) + " did not arrive");
  const Separation<double>& sep = st.min_separation_seen();
  if (sc.size() > 1 && !(sep.distance >= sc.safety_distance))
    out.push_back("min separation " + fmt("%.6g", sep.distance) + " m < safety.uav_separation " +
                  fmt("%.6g", sc.safety_distance) + " m");
  const Clearance<double>& cl = st.min_clearance_seen();
  if (!sc.obstacles.empty() && !(cl.distance > 0))
    out.push_back("min obstacle clearance " + fmt("%.6g", cl.distance) + " m <= 0 (collision)");
  const RunStatistics<double>::BetweenSteps& bu = st.uav_uav_between();
  if (bu.count > 0)
    out.push_back(std::to_string(bu.count) + " UAV-UAV contact" + (bu.count == 1 ? "" : "s") +
                  " between steps, first at t = " + fmt("%.6g", *bu.first_time) +
                  " s (closest " + fmt("%.6g", bu.deepest.distance) + " m, UAV " +
                  std::to_string(bu.deepest.uav + 1) + " and UAV " +
                  std::to_string(bu.deepest.other + 1) + ")");
  const RunStatistics<double>::BetweenSteps& bo = st.uav_obstacle_between();
  if (bo.count > 0)
    out.push_back(std::to_string(bo.count) + " UAV-obstacle contact" +
                  (bo.count == 1 ? "" : "s") + " between steps, first at t = " +
                  fmt("%.6g", *bo.first_time) + " s (deepest " +
                  fmt("%.6g", bo.deepest.distance) + " m, UAV " +
                  std::to_string(bo.deepest.uav + 1) + " through obstacles[" +
                  std::to_string(bo.deepest.other) + "])");
  if (!st.all_finite_seen()) out.push_back("non-finite state (NaN/Inf)");
  for (std::size_t k = 0; k < sc.size(); ++k)
    if (st.frozen(k).frozen())
      out.push_back("UAV " + std::to_string(k + 1) + " frozen from t = " +
                    fmt("%.6g", *st.frozen(k).first_time) +
                    " s (its position did not change while it flew: the step v dt is below the "
                    "rounding of its coordinates)");
  for (std::size_t k = 0; k < sc.size(); ++k)
    if (st.trap(k).trapped())
      out.push_back("UAV " + std::to_string(k + 1) + " trapped from t = " +
                    fmt("%.6g", *st.trap(k).first_time) + " s (no " +
                    fmt("%.6g", sc.metrics.trapped_progress) + " m of progress for " +
                    fmt("%.6g", sc.metrics.trapped_window) + " s)");
  return out;
}

void print_summary(std::FILE* out, const Sim& sim, const RunReport& report,
                   bool check_requested) {
  const Scenario<double>& sc = sim.scenario();
  const RunStatistics<double>& st = sim.statistics();
  const Algorithm alg = sc.controller.algorithm;
  std::fprintf(out, "scenario        %s (%s)\n", terminal_text(sc.name).c_str(),
               terminal_text(report.scenario_file).c_str());
  std::fprintf(out, "algorithm       %s: %s\n", to_string(alg), describe(alg));
  std::fprintf(out, "simulated       %.6g s of %.6g s, %zu steps of %.6g s (stopped: %s)\n",
               sim.time(), sc.duration, sim.step_count(), sc.dt, stop_reason(sim).c_str());
  const double rate =
      report.wall_seconds > 0 ? static_cast<double>(sim.step_count()) / report.wall_seconds : 0;
  std::fprintf(out, "wall time       %.3g s (%.0f steps/s)\n", report.wall_seconds, rate);
  for (std::size_t i = 0; i < report.outputs.size(); ++i)
    std::fprintf(out, "%s%s\n", i == 0 ? "output          " : "                ",
                 terminal_text(report.outputs[i]).c_str());

  const bool metrics = sc.metrics.enabled;
  std::fprintf(out,
               "\n  uav  arrived  at [s]     final distance to target [m]  trapped  stagnated\n");
  for (std::size_t k = 0; k < sc.size(); ++k) {
    const double at = st.arrival_time(k);
    const double d = (sim.states()[k].position - sc.uavs[k].target).norm();
    std::string stag = "-";
    if (metrics) {
      const StagnationRecord<double>& s = sim.metrics().stagnation(k);
      stag = s.stagnated() ? "yes, from t = " + fmt("%.6g", *s.start_time) + " s at (" +
                                 fmt("%.6g", s.position.x()) + ", " + fmt("%.6g", s.position.y()) +
                                 ", " + fmt("%.6g", s.position.z()) + ")"
                           : "no";
    }
    const std::string trapped =
        st.trap(k).trapped() ? "t=" + fmt("%.6g", *st.trap(k).first_time) : "no";
    std::fprintf(out, "  %3zu  %-7s  %-9s  %-28s  %-7s  %s\n", k + 1, at >= 0 ? "yes" : "no",
                 at >= 0 ? fmt("%.6g", at).c_str() : "-", fmt("%.6g", d).c_str(),
                 trapped.c_str(), stag.c_str());
  }
  std::fputc('\n', out);
  if (sc.size() > 0) {
    std::size_t peak = 0, limit = 0;
    for (std::size_t k = 1; k < sc.size(); ++k) {
      if (st.control(k).peak > st.control(peak).peak) peak = k;
      if (st.control(k).time_at_limit > st.control(limit).time_at_limit) limit = k;
    }
    std::fprintf(out,
                 "command |u|     peak %.6g m/s^2, UAV %zu at t = %.6g s; limit %.6g m/s^2, "
                 "longest at it %.6g s (UAV %zu)\n",
                 st.control(peak).peak, peak + 1, st.control(peak).peak_time,
                 effective_max_acceleration(sc.controller), st.control(limit).time_at_limit,
                 limit + 1);
  }

  const Separation<double>& sep = st.min_separation_seen();
  if (sc.size() < 2) {
    std::fprintf(out, "min separation  n/a (one UAV)\n");
  } else {
    std::fprintf(out,
                 "min separation  %.6g m, UAV %d and UAV %d at t = %.6g s (safety.uav_separation "
                 "%.6g m: %s)\n",
                 sep.distance, sep.uav_a, sep.uav_b, st.min_separation_time(), sc.safety_distance,
                 sep.distance >= sc.safety_distance ? "ok" : "VIOLATED");
  }
  const Clearance<double>& cl = st.min_clearance_seen();
  if (sc.obstacles.empty() || cl.obstacle < 0) {
    std::fprintf(out, "min clearance   n/a (no obstacles)\n");
  } else {
    const auto o = static_cast<std::size_t>(cl.obstacle);
    std::fprintf(out, "min clearance   %.6g m, UAV %d to obstacles[%zu] (%s) at t = %.6g s (%s)\n",
                 cl.distance, cl.uav, o, to_string(sc.obstacles[o].body.shape),
                 st.min_clearance_time(), cl.distance > 0 ? "ok" : "COLLISION");
  }
  const auto contacts = [](const RunStatistics<double>::BetweenSteps& b, const char* other,
                           bool other_is_uav) -> std::string {
    if (b.count == 0) return "none";
    return std::to_string(b.count) + (b.count == 1 ? " contact" : " contacts") +
           ", first at t = " + fmt("%.6g", *b.first_time) + " s, closest " +
           fmt("%.6g", b.deepest.distance) + " m (UAV " + std::to_string(b.deepest.uav + 1) +
           ", " + other + std::to_string(other_is_uav ? b.deepest.other + 1 : b.deepest.other) +
           (other_is_uav ? "" : "]") + ")";
  };
  std::fprintf(out, "between steps   UAV-UAV: %s; UAV-obstacle: %s (swept segments)\n",
               contacts(st.uav_uav_between(), "UAV ", true).c_str(),
               contacts(st.uav_obstacle_between(), "obstacles[", false).c_str());
  std::size_t frozen = 0;
  for (std::size_t k = 0; k < sc.size(); ++k) frozen += st.frozen(k).frozen() ? 1 : 0;
  if (frozen > 0)
    std::fprintf(out, "frozen          %zu UAV%s whose position stopped changing while flying "
                      "(coordinates too large for dt: FOUND)\n",
                 frozen, frozen == 1 ? "" : "s");
  if (metrics)
    print_metrics(out, sim);
  else
    std::fprintf(out, "metrics         disabled (metrics.enabled: false)\n");
  std::fprintf(out, "NaN/Inf         %s\n", st.all_finite_seen() ? "none" : "FOUND");
  if (check_requested) {
    const std::vector<std::string> f = check_failures(sim);
    if (f.empty()) {
      std::fprintf(out, "check           passed\n");
    } else {
      std::fprintf(out, "check           FAILED:");
      for (std::size_t i = 0; i < f.size(); ++i)
        std::fprintf(out, "%s %s", i == 0 ? "" : ";", f[i].c_str());
      std::fputc('\n', out);
    }
  }
}

}  // namespace iapf::cli
