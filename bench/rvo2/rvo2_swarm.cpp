// rvo2_swarm: RVO2-3D (ORCA in 3D, github.com/snape/RVO2-3D) flying the swarm benchmark's UAVs,
// for comparison with iapf_swarm_bench in the same run (scripts/bench-swarm.sh). Uses only
// RVO2-3D's public API (RVO::RVOSimulator: setTimeStep, setAgentDefaults, addAgent,
// setAgentVelocity, setAgentPrefVelocity, getAgentPosition, doStep) and links its library; none
// of its code is in this repository. Built twice (bench/rvo2/CMakeLists.txt): against its
// default build and against its LTO build.
//
// Same workload as iapf_swarm_bench, as far as RVO2-3D can express it:
//  * the same N start positions, start velocities and goals: read from the file that
//    `iapf_swarm_bench --export-world FILE` writes (swarm_world_file.hpp);
//  * neighbour distance = iapf's sensing range (100 m), so each agent considers the same UAVs;
//    max neighbours large enough not to cut that set (default 64; iapf senses ~33 on average at
//    the default density); radius = half iapf's safety distance; max speed and time step = iapf's;
//    time horizon = sensing range / max speed (10 s: a neighbour at the edge of the range can be
//    reached within it);
//  * each step: preferred velocity towards the goal at max speed (slower within one step of
//    it), then doStep() (kd-tree build, neighbours, ORCA linear programs, integration: OpenMP-
//    parallel over agents with OMP_NUM_THREADS threads);
//  * RVO2-3D has no obstacles: iapf's M obstacles are not flown here, and it has no formation,
//    consensus or run metrics either. The comparison is for the same UAVs, not the same work.
//
// Measured exactly as iapf_swarm_bench measures (swarm_measure.hpp): each repetition a fresh
// RVOSimulator (not timed), 3 warm-up steps, `--steps` timed steps; wall time, CPU of all
// threads, peak RSS per repetition. Every repetition must end in the same state (ORCA per agent
// reads only the previous step's state, so any thread count gives the same result): otherwise
// the program fails. JSON lines on stdout, a summary on stderr. Exit 0 success, 1 failure, 2 bad
// arguments.
#include <RVO.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "../swarm_measure.hpp"
#include "../swarm_world_file.hpp"

namespace {

constexpr std::size_t kWarmup = 3;

const char* const kUsage =
    "usage: rvo2_swarm --world FILE [--reps R] [--steps S] [--max-neighbors K]\n"
    "                  [--time-horizon SECONDS] [--label TEXT]\n"
    "\n"
    "  --world FILE        written by iapf_swarm_bench --export-world FILE\n"
    "  --reps R            repetitions, each with a fresh RVOSimulator (>= 1; default 5)\n"
    "  --steps S           timed steps per repetition, after 3 warm-up steps (>= 1; default 20)\n"
    "  --max-neighbors K   RVO2-3D's maxNeighbors (>= 1; default 64)\n"
    "  --time-horizon T    RVO2-3D's timeHorizon [s] (> 0; default sensing range / max speed)\n"
    "  --label TEXT        copied into every JSON line (default rvo2)\n"
    "Threads: OMP_NUM_THREADS (RVO2-3D's doStep is an OpenMP loop).\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "rvo2_swarm: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

std::string json_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    r += c;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_path, label = "rvo2";
  unsigned long long reps = 5, steps = 20, max_neighbors = 64;
  double time_horizon = 0;  // 0: sensing range / max speed
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg != "--world" && arg != "--reps" && arg != "--steps" && arg != "--max-neighbors" &&
        arg != "--time-horizon" && arg != "--label")
      return usage_error("unknown argument '" + arg + "'");
    if (a + 1 >= argc) return usage_error(arg + " needs a value");
    const char* v = argv[++a];
    const std::string bad = "bad value for " + arg + ": '" + v + "'";
    if (arg == "--world") {
      world_path = v;
    } else if (arg == "--label") {
      label = v;
    } else if (arg == "--time-horizon") {
      if (!iapf_bench::parse_double(v, time_horizon) || !(time_horizon > 0))
        return usage_error(bad + " (seconds > 0)");
    } else {
      unsigned long long u = 0;
      if (!iapf_bench::parse_u64(v, u) || u < 1 || u > 100000000)
        return usage_error(bad + " (an integer >= 1)");
      (arg == "--reps" ? reps : arg == "--steps" ? steps : max_neighbors) = u;
    }
  }
  if (world_path.empty()) return usage_error("--world FILE is required");

  iapf_bench::WorldFile w;
  std::string err;
  if (!iapf_bench::read_world_file(world_path, w, err)) {
    std::fprintf(stderr, "rvo2_swarm: %s\n", err.c_str());
    return 1;
  }
  if (w.n == 0 || !(w.dt > 0) || !(w.max_speed > 0) || !(w.sensing_range > 0)) {
    std::fprintf(stderr, "rvo2_swarm: %s: empty world or non-positive dt, speed or range\n",
                 world_path.c_str());
    return 1;
  }
  if (time_horizon == 0) time_horizon = w.sensing_range / w.max_speed;
  const float dt = static_cast<float>(w.dt), max_speed = static_cast<float>(w.max_speed),
              range = static_cast<float>(w.sensing_range),
              radius = static_cast<float>(0.5 * w.safety_distance);
  const std::size_t n = static_cast<std::size_t>(w.n);
  std::vector<RVO::Vector3> goals(n);
  for (std::size_t i = 0; i < n; ++i)
    goals[i] = RVO::Vector3(static_cast<float>(w.uavs[i].goal[0]),
                            static_cast<float>(w.uavs[i].goal[1]),
                            static_cast<float>(w.uavs[i].goal[2]));
#ifdef _OPENMP
  const int omp_threads = omp_get_max_threads();
#else
  const int omp_threads = 0;  // RVO2-3D built without OpenMP: doStep runs on the caller only
#endif
  const std::string lab = json_escape(label);
  const double agent_steps = static_cast<double>(n) * static_cast<double>(steps);

  std::vector<double> rate, cpu_us, step_ms, peak;
  std::string first_checksum;
  for (unsigned long long r = 0; r < reps; ++r) {
    const bool peak_per_rep = iapf_bench::reset_peak_rss();
    const double b0 = iapf_bench::wall_seconds();
    std::unique_ptr<RVO::RVOSimulator> sim(new RVO::RVOSimulator());
    sim->setTimeStep(dt);
    sim->setAgentDefaults(range, static_cast<std::size_t>(max_neighbors),
                          static_cast<float>(time_horizon), radius, max_speed);
    for (std::size_t i = 0; i < n; ++i) {
      const iapf_bench::WorldFileUav& u = w.uavs[i];
      const std::size_t id = sim->addAgent(RVO::Vector3(static_cast<float>(u.start[0]),
                                                        static_cast<float>(u.start[1]),
                                                        static_cast<float>(u.start[2])));
      if (id == RVO::RVO3D_ERROR) {
        std::fprintf(stderr, "rvo2_swarm: addAgent failed\n");
        return 1;
      }
      sim->setAgentVelocity(id, RVO::Vector3(static_cast<float>(u.velocity[0]),
                                             static_cast<float>(u.velocity[1]),
                                             static_cast<float>(u.velocity[2])));
    }
    const double build_s = iapf_bench::wall_seconds() - b0;
    // One step as a user of RVO2-3D writes it: preferred velocities towards the goals, doStep().
    const auto step = [&] {
      for (std::size_t i = 0; i < n; ++i) {
        RVO::Vector3 v = goals[i] - sim->getAgentPosition(i);
        const float d = RVO::abs(v);
        const float reach = max_speed * dt;  // within one step of the goal: land on it
        if (d > reach) v = v * (max_speed / d);
        else v = v / dt;
        sim->setAgentPrefVelocity(i, v);
      }
      sim->doStep();
    };
    for (std::size_t k = 0; k < kWarmup; ++k) step();
    const iapf_bench::RepTiming t = iapf_bench::time_steps(static_cast<std::size_t>(steps), step);
    const double peak_mb = iapf_bench::peak_rss_mb();
    const double rss_mb = iapf_bench::current_rss_mb();
    double sum = 0, neighbours = 0;
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      const RVO::Vector3& p = sim->getAgentPosition(i);
      const RVO::Vector3& v = sim->getAgentVelocity(i);
      for (std::size_t a = 0; a < 3; ++a) {
        finite = finite && std::isfinite(p[a]) && std::isfinite(v[a]);
        sum += static_cast<double>(p[a]) + 1e-3 * static_cast<double>(v[a]);
      }
      neighbours += static_cast<double>(sim->getAgentNumAgentNeighbors(i));
    }
    char checksum[40];
    std::snprintf(checksum, sizeof checksum, "%.17g", sum);
    sim.reset();

    const double rps = agent_steps / t.wall_s;
    const double cus = 1e6 * t.cpu_s / agent_steps;
    const double sms = 1e3 * t.wall_s / static_cast<double>(steps);
    rate.push_back(rps);
    cpu_us.push_back(cus);
    step_ms.push_back(sms);
    peak.push_back(peak_mb);
    std::printf(
        "{\"kind\": \"rep\", \"impl\": \"rvo2\", \"label\": \"%s\", \"rep\": %llu, \"n\": %zu, "
        "\"m\": %llu, \"obstacles_flown\": 0, \"threads\": %d, \"max_neighbors\": %llu, "
        "\"time_horizon_s\": %.4g, \"neighbors_mean\": %.3f, \"scalar\": \"float\", \"warmup\": "
        "%zu, \"steps\": %llu, \"build_s\": %.4f, \"wall_s\": %.6f, \"cpu_s\": %.6f, "
        "\"agent_steps_per_s\": %.6g, \"cpu_us_per_agent_step\": %.6g, \"cpu_per_wall\": %.3f, "
        "\"step_ms\": %.6g, \"peak_rss_mb\": %.1f, \"peak_scope\": \"%s\", \"rss_mb\": %.1f, "
        "\"finite\": %s, \"checksum\": \"%s\"}\n",
        lab.c_str(), r, n, static_cast<unsigned long long>(w.m), omp_threads, max_neighbors,
        time_horizon, neighbours / static_cast<double>(n), kWarmup, steps, build_s, t.wall_s,
        t.cpu_s, rps, cus, t.cpu_s / t.wall_s, sms, peak_mb, peak_per_rep ? "rep" : "process",
        rss_mb, finite ? "true" : "false", checksum);
    std::fflush(stdout);
    if (!iapf_bench::same_end_state("rvo2_swarm", r, finite, checksum, first_checksum))
      return 1;
  }
  const auto sr = iapf_bench::summarize(rate), sc = iapf_bench::summarize(cpu_us),
             ss = iapf_bench::summarize(step_ms), sp = iapf_bench::summarize(peak);
  std::printf(
      "{\"kind\": \"summary\", \"impl\": \"rvo2\", \"label\": \"%s\", \"n\": %zu, \"m\": %llu, "
      "\"obstacles_flown\": 0, \"threads\": %d, \"reps\": %llu, \"steps\": %llu, %s, %s, %s, "
      "\"peak_rss_mb_max\": %.1f}\n",
      lab.c_str(), n, static_cast<unsigned long long>(w.m), omp_threads, reps, steps,
      iapf_bench::summary_json("agent_steps_per_s", sr).c_str(),
      iapf_bench::summary_json("cpu_us_per_agent_step", sc).c_str(),
      iapf_bench::summary_json("step_ms", ss).c_str(), sp.max);
  std::fprintf(stderr,
               "%s N=%zu (RVO2-3D, no obstacles) OpenMP threads=%d: %llu fresh simulators x %llu "
               "steps\n  agent-steps/s (wall): median %.3g [min %.3g, max %.3g]; CPU per "
               "agent-step (all threads): median %.3g us; peak RSS %.0f MB\n",
               label.c_str(), n, omp_threads, reps, steps, sr.median, sr.min, sr.max, sc.median,
               sp.max);
  return 0;
}
