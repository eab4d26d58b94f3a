#include "summary_json.hpp"

#include <vector>

#include "json_writer.hpp"
#include "recorder.hpp"
#include "summary.hpp"

namespace iapf::cli {

namespace {

void episodes(JsonWriter& j, const char* name, const EpisodeCount<double>* e) {
  j.key(name).begin_object();
  if (e)
    j.key("count").value(e->count).key("first_time").value(e->first_time);
  else
    j.key("count").null().key("first_time").null();
  j.end_object();
}

/// Contacts between samples (RunStatistics::BetweenSteps): count, first time, the deepest.
void between(JsonWriter& j, const char* name, const char* other,
             const RunStatistics<double>::BetweenSteps& b, bool other_is_uav) {
  j.key(name).begin_object();
  j.key("count").value(b.count).key("first_time").value(b.first_time);
  j.key("deepest");
  if (b.count > 0) {
    j.begin_object();
    j.key("uav").value(std::size_t{b.deepest.uav} + 1);
    j.key(other).value(std::size_t{b.deepest.other} + (other_is_uav ? 1 : 0));
    j.key("distance").value(b.deepest.distance).key("time").value(b.deepest.time);
    j.end_object();
  } else {
    j.null();
  }
  j.end_object();
}

}  // namespace

std::string summary_json(const Sim& sim, const std::string& scenario_file) {
  const Scenario<double>& sc = sim.scenario();
  const RunStatistics<double>& st = sim.statistics();
  const FormationMetrics<double>& fm = sim.metrics();
  const bool on = sc.metrics.enabled;  // off: the streaming metrics were never observed
  const Algorithm alg = sc.controller.algorithm;
  JsonWriter j;
  j.begin_object(true);
  j.key("scenario").value(sc.name);
  j.key("file").value(scenario_file);
  j.key("algorithm").value(to_string(alg));
  j.key("algorithm_name").value(describe(alg));
  j.key("dt").value(sc.dt);
  j.key("duration").value(sc.duration);
  j.key("simulated_time").value(sim.time());
  j.key("steps").value(sim.step_count());
  j.key("stopped_because").value(stopped_by_duration(sim) ? "duration" : "all_arrived");

  j.key("thresholds").begin_object();
  j.key("arrival_tolerance").value(sc.stop.arrival_tolerance);
  j.key("arrival_speed").value(sc.stop.arrival_speed);
  j.key("safety_distance").value(sc.safety_distance);
  j.key("formation_tolerance").value(sc.metrics.formation_tolerance);
  j.key("velocity_tolerance").value(sc.metrics.velocity_tolerance);
  j.key("hold_time").value(sc.metrics.hold_time);
  j.key("stagnation_speed").value(sc.metrics.stagnation_speed);
  j.key("stagnation_time").value(sc.metrics.stagnation_time);
  j.key("trapped_window").value(sc.metrics.trapped_window);
  j.key("trapped_progress").value(sc.metrics.trapped_progress);
  j.key("acceleration_limit").value(effective_max_acceleration(sc.controller));
  j.key("encounter_distance").value(sc.effective_encounter_distance());
  j.end_object();

  j.key("uavs").begin_array(true);
  for (std::size_t k = 0; k < sc.size(); ++k) {
    const double at = st.arrival_time(k);
    j.begin_object();
    j.key("id").value(k + 1);
    j.key("arrived").value(at >= 0);
    j.key("arrival_time");
    if (at >= 0)
      j.value(at);
    else
      j.null();
    j.key("final_distance").value((sim.states()[k].position - sc.uavs[k].target).norm());
    if (on) {
      const StagnationRecord<double>& s = fm.stagnation(k);
      j.key("stagnated").value(s.stagnated());
      j.key("stagnation_time").value(s.start_time);
      j.key("stagnation_position");
      if (s.stagnated()) {
        j.begin_array();
        for (int i = 0; i < 3; ++i) j.value(s.position[i]);
        j.end_array();
      } else {
        j.null();
      }
    } else {
      j.key("stagnated").null().key("stagnation_time").null().key("stagnation_position").null();
    }
    const RunStatistics<double>::TrapRecord& tr = st.trap(k);
    j.key("trapped").value(tr.trapped());
    j.key("trapped_time").value(tr.first_time);
    j.key("trapped_position");
    if (tr.trapped()) {
      j.begin_array();
      for (int i = 0; i < 3; ++i) j.value(tr.first_position[i]);
      j.end_array();
    } else {
      j.null();
    }
    j.key("trapped_at_end").value(tr.trapped_now);
    const RunStatistics<double>::ControlRecord& cr = st.control(k);
    j.key("peak_acceleration").value(cr.peak);
    j.key("peak_acceleration_time").value(cr.peak_time);
    j.key("time_at_acceleration_limit").value(cr.time_at_limit);
    const RunStatistics<double>::FrozenRecord fr = st.frozen(k);
    j.key("frozen_steps").value(fr.steps).key("frozen_time").value(fr.first_time);
    j.end_object();
  }
  j.end_array();

  std::size_t peak_uav = 0, limit_uav = 0;
  for (std::size_t k = 1; k < sc.size(); ++k) {
    if (st.control(k).peak > st.control(peak_uav).peak) peak_uav = k;
    if (st.control(k).time_at_limit > st.control(limit_uav).time_at_limit) limit_uav = k;
  }
  j.key("control").begin_object();
  j.key("acceleration_limit").value(effective_max_acceleration(sc.controller));
  if (sc.size() > 0) {
    j.key("peak_acceleration").value(st.control(peak_uav).peak);
    j.key("peak_acceleration_uav").value(peak_uav + 1);
    j.key("peak_acceleration_time").value(st.control(peak_uav).peak_time);
    j.key("max_time_at_limit").value(st.control(limit_uav).time_at_limit);
    j.key("max_time_at_limit_uav").value(limit_uav + 1);
  }
  j.end_object();
  j.key("trapped").value(st.any_trapped());

  j.key("collisions").begin_object();
  episodes(j, "uav_uav", on ? &fm.uav_uav_collisions() : nullptr);
  episodes(j, "uav_obstacle", on ? &fm.uav_obstacle_collisions() : nullptr);
  // Always checked (metrics on or off): each step's swept segments, contacts the samples missed.
  j.key("between_steps").begin_object();
  between(j, "uav_uav", "other_uav", st.uav_uav_between(), true);
  between(j, "uav_obstacle", "obstacle", st.uav_obstacle_between(), false);
  j.end_object();
  j.end_object();
  j.key("frozen").value(st.any_frozen());

  const Separation<double>& sep = st.min_separation_seen();
  j.key("min_separation").begin_object();
  if (sc.size() >= 2 && sep.uav_a > 0)
    j.key("distance")
        .value(sep.distance)
        .key("uav_a")
        .value(sep.uav_a)
        .key("uav_b")
        .value(sep.uav_b)
        .key("time")
        .value(st.min_separation_time());
  else
    j.key("distance").null().key("uav_a").null().key("uav_b").null().key("time").null();
  j.end_object();

  const Clearance<double>& cl = st.min_clearance_seen();
  j.key("min_clearance").begin_object();
  if (!sc.obstacles.empty() && cl.obstacle >= 0)
    j.key("distance")
        .value(cl.distance)
        .key("uav")
        .value(cl.uav)
        .key("obstacle")
        .value(cl.obstacle)
        .key("type")
        .value(to_string(sc.obstacles[static_cast<std::size_t>(cl.obstacle)].body.shape))
        .key("time")
        .value(st.min_clearance_time());
  else
    j.key("distance")
        .null()
        .key("uav")
        .null()
        .key("obstacle")
        .null()
        .key("type")
        .null()
        .key("time")
        .null();
  j.end_object();

  j.key("obstacles").begin_array(true);
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
    j.begin_object();
    j.key("obstacle").value(o);
    j.key("type").value(to_string(sc.obstacles[o].body.shape));
    j.key("moving").value(sc.obstacles[o].moving);
    const ObstacleClearance<double>* c = on ? &fm.obstacle_clearance(o) : nullptr;
    if (c && c->uav > 0)
      j.key("min_clearance").value(c->distance).key("uav").value(c->uav).key("time").value(c->time);
    else
      j.key("min_clearance").null().key("uav").null().key("time").null();
    j.end_object();
  }
  j.end_array();

  if (on) {
    const RecoveryTime<double> r = fm.formation_recovery();
    j.key("last_obstacle_encounter").value(fm.last_obstacle_encounter());
    j.key("formation_recovery").begin_object();
    j.key("time").value(r.time).key("after_encounter").value(r.after_encounter);
    j.end_object();
    j.key("velocity_consensus_time").value(fm.velocity_consensus_time());
    // The formation at the end, whether or not an encounter lasted until then (a target within
    // encounter_distance of an obstacle leaves no "after the last encounter").
    j.key("final_formation_error").value(fm.current().max_formation_error);
  } else {
    j.key("last_obstacle_encounter").null();
    j.key("formation_recovery")
        .begin_object()
        .key("time")
        .null()
        .key("after_encounter")
        .null()
        .end_object();
    j.key("velocity_consensus_time").null();
    j.key("final_formation_error").null();
  }
  j.key("all_finite").value(st.all_finite_seen());
  j.key("metrics_enabled").value(on);

  const std::vector<std::string> failures = check_failures(sim);
  j.key("check").begin_object();
  j.key("passed").value(failures.empty());
  j.key("failures").begin_array();
  for (const std::string& f : failures) j.value(f);
  j.end_array();
  j.end_object();

  j.end_object();
  return j.str();
}

}  // namespace iapf::cli
