// iapf_swarm_bench: what a user's swarm run costs, per agent-step (one UAV, one step), measured
// the way issue 12 asks (docs/performance.md, "Benchmarks that measure what users run"):
//
//  * every repetition builds a FRESH iapf::Simulator from the same generated scenario (the world
//    is generated once; building the simulator is not timed), runs 3 warm-up steps, then times
//    `--steps` steps. Stepping one simulator across repetitions (bench_simulator.cpp) times one
//    run's consecutive stretches, which share its state and caches, and so understates spread;
//  * wall time (steady_clock) and the CPU time of ALL threads (CLOCK_PROCESS_CPUTIME_ID: the
//    pool's workers and their spinning included, not only the main thread);
//  * peak resident memory per repetition (VmHWM, reset before each build where the kernel allows);
//  * UAV density fixed by N, M obstacles added into the same cube, each UAV linked to its k
//    nearest UAVs (swarm_world.hpp), with the fraction of sensed UAVs that are linked reported;
//  * only the public API of iapf::Simulator (constructor, step(), states(), threads()), so that
//    this keeps compiling while the simulator's internals change.
//
// Output: one JSON object per line on stdout ("world", one "rep" per repetition, "summary"), a
// readable summary on stderr. Every repetition must end in the same state, bit for bit (a fresh
// simulator of the same scenario; any thread count): otherwise the state was not fresh, and the
// program fails. Exit status: 0 success, 1 failure (invalid scenario, world not placeable,
// non-finite state, repetitions that disagree, export failed), 2 bad arguments.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iapf/sim/simulator.hpp>
#include <memory>
#include <string>
#include <vector>

#include "swarm_measure.hpp"
#include "swarm_world.hpp"
#include "swarm_world_file.hpp"

namespace {

constexpr std::size_t kWarmup = 3;  // steps before the timed window: thread pool awake, caches hot

struct Options {
  iapf_bench::SwarmWorldOptions world;
  unsigned threads = 1;
  bool broadphase = true;
  std::size_t reps = 5;
  std::size_t steps = 20;
  bool use_float = false;
  std::string export_world;
  std::string label = "iapf";
};

const char* const kUsage =
    "usage: iapf_swarm_bench [--n N] [--m M] [--threads T] [--metrics on|off] [--reps R]\n"
    "                        [--steps S] [--seed X] [--float] [--cell METRES]\n"
    "                        [--band METRES] [--k K] [--graph knn|ring] [--broadphase on|off]\n"
    "                        [--export-world FILE] [--label TEXT]\n"
    "\n"
    "  --n N            UAVs (>= 1; default 1000), one per cell^3, in an altitude band of\n"
    "                   height H over a square of side sqrt(N cell^3 / H)\n"
    "  --m M            obstacles in the same box (>= 0; default 0)\n"
    "  --threads T      simulator threads (0 = all hardware threads; default 1)\n"
    "  --metrics on|off formation metrics (the CLI's default: on)\n"
    "  --reps R         repetitions, each with a fresh simulator (0: world only; default 5)\n"
    "  --steps S        timed steps per repetition, after 3 warm-up steps (>= 1; default 20)\n"
    "  --seed X         world seed (default 1)\n"
    "  --float          Simulator<float> instead of Simulator<double>\n"
    "  --cell METRES    one UAV per cell^3 (> 0; default 50)\n"
    "  --band METRES    height H of the altitude band, z from 10 m (default 200; 0: a cube\n"
    "                   of side cell * cbrt(N))\n"
    "  --k K            links to the K nearest UAVs at the start (>= 1; default 4)\n"
    "  --graph knn|ring knn (default), or the old ring i +- 1, i +- 2 over random positions\n"
    "  --broadphase on|off  off: the all-pairs reference (O(N^2 + N M) per step)\n"
    "  --export-world FILE  write starts, velocities and goals for bench/rvo2/rvo2_swarm\n"
    "  --label TEXT     copied into every JSON line (default iapf)\n"
    "\n"
    "Prints JSON lines on stdout (world, rep..., summary), a summary on stderr.\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "iapf_swarm_bench: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

/// Parses argv into `o`; returns -1 to go on, else the exit status.
int parse(int argc, char** argv, Options& o) {
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (arg == "--float") {
      o.use_float = true;
      continue;
    }
    static const char* const kValued[] = {"--n",     "--m",    "--threads", "--metrics",
                                          "--reps",  "--steps", "--seed",   "--cell", "--band",
                                          "--k",     "--graph", "--broadphase", "--export-world",
                                          "--label"};
    bool known = false;
    for (const char* k : kValued) known = known || arg == k;
    if (!known) return usage_error("unknown argument '" + arg + "'");
    if (a + 1 >= argc) return usage_error(arg + " needs a value");
    const char* v = argv[++a];
    unsigned long long u = 0;
    double d = 0;
    const auto uint_in = [&](unsigned long long lo, unsigned long long hi) {
      return iapf_bench::parse_u64(v, u) && u >= lo && u <= hi;
    };
    const auto on_off = [&](bool& out) {
      if (std::strcmp(v, "on") == 0) out = true;
      else if (std::strcmp(v, "off") == 0) out = false;
      else return false;
      return true;
    };
    const std::string bad = std::string("bad value for ") + arg + ": '" + v + "'";
    if (arg == "--n") {
      if (!uint_in(1, 0xffffffffULL)) return usage_error(bad + " (an integer >= 1)");
      o.world.n = u;
    } else if (arg == "--m") {
      if (!uint_in(0, 0xffffffffULL)) return usage_error(bad + " (an integer >= 0)");
      o.world.m = u;
    } else if (arg == "--threads") {
      if (!uint_in(0, 4096)) return usage_error(bad + " (an integer 0-4096; 0 = all)");
      o.threads = static_cast<unsigned>(u);
    } else if (arg == "--metrics") {
      if (!on_off(o.world.metrics)) return usage_error(bad + " (on or off)");
    } else if (arg == "--broadphase") {
      if (!on_off(o.broadphase)) return usage_error(bad + " (on or off)");
    } else if (arg == "--reps") {
      if (!uint_in(0, 100000)) return usage_error(bad + " (an integer >= 0)");
      o.reps = u;
    } else if (arg == "--steps") {
      if (!uint_in(1, 100000000)) return usage_error(bad + " (an integer >= 1)");
      o.steps = u;
    } else if (arg == "--seed") {
      if (!iapf_bench::parse_u64(v, u)) return usage_error(bad + " (an unsigned integer)");
      o.world.seed = u;
    } else if (arg == "--cell") {
      if (!iapf_bench::parse_double(v, d) || !(d > 0)) return usage_error(bad + " (metres > 0)");
      o.world.cell = d;
    } else if (arg == "--band") {
      if (!iapf_bench::parse_double(v, d) || !(d >= 0))
        return usage_error(bad + " (metres >= 0; 0 = a cube)");
      o.world.band = d;
    } else if (arg == "--k") {
      if (!uint_in(1, 1000)) return usage_error(bad + " (an integer 1-1000)");
      o.world.k = u;
    } else if (arg == "--graph") {
      if (std::strcmp(v, "knn") == 0) o.world.graph = iapf_bench::SwarmGraph::knn;
      else if (std::strcmp(v, "ring") == 0) o.world.graph = iapf_bench::SwarmGraph::ring;
      else return usage_error(bad + " (knn or ring)");
    } else if (arg == "--export-world") {
      if (!*v) return usage_error(bad);
      o.export_world = v;
    } else {  // --label
      o.label = v;
    }
  }
  return -1;
}

/// JSON string contents: labels are the only free text we print.
std::string json_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    r += c;
  }
  return r;
}

std::string load_average() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "";
  double a = 0, b = 0, c = 0;
  const int got = std::fscanf(f, "%lf %lf %lf", &a, &b, &c);
  std::fclose(f);
  if (got != 3) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

template <class S>
int run(const Options& o) {
  const char* scalar = sizeof(S) == sizeof(float) ? "float" : "double";
  const std::string label = json_escape(o.label);
  const std::string load_start = load_average();

  // The world: generated once, copied into each repetition's fresh simulator (not timed).
  iapf_bench::SwarmWorldStats ws;
  iapf::Scenario<S> scenario;
  const double g0 = iapf_bench::wall_seconds();
  try {
    scenario = iapf_bench::make_swarm_world<S>(o.world, ws);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "iapf_swarm_bench: %s\n", e.what());
    return 1;
  }
  const double generate_s = iapf_bench::wall_seconds() - g0;
  std::printf(
      "{\"kind\": \"world\", \"impl\": \"iapf\", \"label\": \"%s\", \"n\": %zu, \"m\": %zu, "
      "\"seed\": %llu, \"cell_m\": %.6g, \"side_m\": %.6g, \"height_m\": %.6g, "
      "\"obstacles_per_cell3\": %.6g, "
      "\"graph\": \"%s\", \"k\": %zu, \"edges\": %zu, \"components\": %zu, \"bridges\": %zu, "
      "\"sensing_range_m\": %.6g, \"d_omax_m\": %.6g, \"sensed_mean\": %.4f, \"linked_mean\": "
      "%.4f, \"linked_sensed_mean\": %.4f, \"link_fraction\": %.4f, "
      "\"obstacles_in_range_mean\": %.4f, \"moving_obstacles\": %zu, \"start_draws\": %zu, "
      "\"moved_targets\": %zu, \"generate_s\": %.4f}\n",
      label.c_str(), o.world.n, o.world.m, static_cast<unsigned long long>(o.world.seed),
      o.world.cell, ws.side, ws.height, ws.obstacles_per_cell3,
      o.world.graph == iapf_bench::SwarmGraph::knn ? "knn" : "ring", o.world.k, ws.edges,
      ws.components, ws.bridges, static_cast<double>(scenario.effective_sensing_range()),
      static_cast<double>(scenario.controller.repulsive.d_max), ws.sensed, ws.linked,
      ws.linked_sensed, ws.link_fraction, ws.obstacles_in_range, ws.moving, ws.start_attempts,
      ws.moved_targets, generate_s);
  std::fflush(stdout);

  if (!o.export_world.empty()) {
    iapf_bench::WorldFile wf;
    wf.n = o.world.n;
    wf.m = o.world.m;
    wf.seed = o.world.seed;
    wf.cell = o.world.cell;
    wf.side = ws.side;
    wf.dt = static_cast<double>(scenario.dt);
    wf.max_speed = static_cast<double>(scenario.dynamics.max_speed);
    wf.sensing_range = static_cast<double>(scenario.effective_sensing_range());
    wf.safety_distance = static_cast<double>(scenario.safety_distance);
    wf.uavs.resize(scenario.uavs.size());
    for (std::size_t i = 0; i < scenario.uavs.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        wf.uavs[i].start[a] = static_cast<double>(scenario.uavs[i].start.position[a]);
        wf.uavs[i].velocity[a] = static_cast<double>(scenario.uavs[i].start.velocity[a]);
        wf.uavs[i].goal[a] = static_cast<double>(scenario.uavs[i].target[a]);
      }
    std::string err;
    if (!iapf_bench::write_world_file(o.export_world, wf, err)) {
      std::fprintf(stderr, "iapf_swarm_bench: %s\n", err.c_str());
      return 1;
    }
  }
  if (o.reps == 0) return 0;

  iapf::SimulatorOptions so;
  so.threads = o.threads;
  so.broadphase = o.broadphase;
  const double n = static_cast<double>(o.world.n);
  const double agent_steps = n * static_cast<double>(o.steps);
  std::vector<double> rate, cpu_us, step_ms, peak;
  std::string first_checksum;
  unsigned threads_used = 0;
  for (std::size_t r = 0; r < o.reps; ++r) {
    // Per-repetition peak: reset the high-water mark to what is resident now (the cached world
    // and whatever the allocator kept of the previous simulator), then build.
    const bool peak_per_rep = iapf_bench::reset_peak_rss();
    std::unique_ptr<iapf::Simulator<S>> sim;
    const double b0 = iapf_bench::wall_seconds();
    try {
      sim = std::make_unique<iapf::Simulator<S>>(scenario, so);  // a copy: the cache stays
    } catch (const std::exception& e) {
      std::fprintf(stderr, "iapf_swarm_bench: %s\n", e.what());
      return 1;
    }
    const double build_s = iapf_bench::wall_seconds() - b0;
    threads_used = sim->threads();
    for (std::size_t w = 0; w < kWarmup; ++w) sim->step();
    const iapf_bench::RepTiming t = iapf_bench::time_steps(o.steps, [&] { sim->step(); });
    const double peak_mb = iapf_bench::peak_rss_mb();
    const double rss_mb = iapf_bench::current_rss_mb();

    // The end state: a checksum that every repetition must reproduce exactly, and a finiteness
    // check (a broken run must not produce a benchmark figure).
    double sum = 0;
    bool finite = true;
    for (const auto& s : sim->states()) {
      finite = finite && s.position.allFinite() && s.velocity.allFinite();
      sum += static_cast<double>(s.position.sum()) + 1e-3 * static_cast<double>(s.velocity.sum());
    }
    char checksum[40];
    std::snprintf(checksum, sizeof checksum, "%.17g", sum);
    sim.reset();  // join the pool and free before the next repetition builds

    const double rps = agent_steps / t.wall_s;
    const double cus = 1e6 * t.cpu_s / agent_steps;
    const double sms = 1e3 * t.wall_s / static_cast<double>(o.steps);
    rate.push_back(rps);
    cpu_us.push_back(cus);
    step_ms.push_back(sms);
    peak.push_back(peak_mb);
    std::printf(
        "{\"kind\": \"rep\", \"impl\": \"iapf\", \"label\": \"%s\", \"rep\": %zu, \"n\": %zu, "
        "\"m\": %zu, \"threads\": %u, \"threads_used\": %u, \"metrics\": %s, \"broadphase\": %s, "
        "\"scalar\": \"%s\", \"warmup\": %zu, \"steps\": %zu, \"build_s\": %.4f, \"wall_s\": "
        "%.6f, \"cpu_s\": %.6f, \"agent_steps_per_s\": %.6g, \"cpu_us_per_agent_step\": %.6g, "
        "\"cpu_per_wall\": %.3f, \"step_ms\": %.6g, \"peak_rss_mb\": %.1f, \"peak_scope\": "
        "\"%s\", \"rss_mb\": %.1f, \"finite\": %s, \"checksum\": \"%s\"}\n",
        label.c_str(), r, o.world.n, o.world.m, o.threads, threads_used,
        o.world.metrics ? "true" : "false", o.broadphase ? "true" : "false", scalar, kWarmup,
        o.steps, build_s, t.wall_s, t.cpu_s, rps, cus, t.cpu_s / t.wall_s, sms, peak_mb,
        peak_per_rep ? "rep" : "process", rss_mb, finite ? "true" : "false", checksum);
    std::fflush(stdout);
    if (!iapf_bench::same_end_state("iapf_swarm_bench", r, finite, checksum, first_checksum,
                                    ": the simulators were not fresh or not deterministic"))
      return 1;
  }

  const auto sr = iapf_bench::summarize(rate), sc = iapf_bench::summarize(cpu_us),
             ss = iapf_bench::summarize(step_ms), sp = iapf_bench::summarize(peak);
  const std::string load_end = load_average();
  std::printf(
      "{\"kind\": \"summary\", \"impl\": \"iapf\", \"label\": \"%s\", \"n\": %zu, \"m\": %zu, "
      "\"threads\": %u, \"threads_used\": %u, \"metrics\": %s, \"broadphase\": %s, \"scalar\": "
      "\"%s\", \"reps\": %zu, \"steps\": %zu, %s, %s, %s, \"peak_rss_mb_max\": %.1f, "
      "\"link_fraction\": %.4f, \"sensed_mean\": %.4f, \"obstacles_in_range_mean\": %.4f, "
      "\"loadavg_start\": \"%s\", \"loadavg_end\": \"%s\"}\n",
      label.c_str(), o.world.n, o.world.m, o.threads, threads_used,
      o.world.metrics ? "true" : "false", o.broadphase ? "true" : "false", scalar, o.reps,
      o.steps, iapf_bench::summary_json("agent_steps_per_s", sr).c_str(),
      iapf_bench::summary_json("cpu_us_per_agent_step", sc).c_str(),
      iapf_bench::summary_json("step_ms", ss).c_str(), sp.max, ws.link_fraction, ws.sensed,
      ws.obstacles_in_range, load_start.c_str(), load_end.c_str());
  std::fprintf(stderr,
               "iapf N=%zu M=%zu threads=%u (%u used) metrics=%s %s: %zu fresh simulators x %zu "
               "steps (after %zu warm-up)\n"
               "  world: %.0f m x %.0f m x %.0f m, %.3f obstacles per cell^3, %.1f UAVs sensed, "
               "%.2f linked (%.1f%% of the sensed are linked), %.2f obstacles within d_omax, %zu "
               "bridges\n"
               "  agent-steps/s (wall): median %.3g [min %.3g, max %.3g]",
               o.world.n, o.world.m, o.threads, threads_used, o.world.metrics ? "on" : "off",
               scalar, o.reps, o.steps, kWarmup, ws.side, ws.side, ws.height,
               ws.obstacles_per_cell3, ws.sensed, ws.linked, 100 * ws.link_fraction,
               ws.obstacles_in_range, ws.bridges, sr.median, sr.min, sr.max);
  if (sr.has_interval)
    std::fprintf(stderr, ", 95%% CI of the median [%.3g, %.3g]", sr.lo, sr.hi);
  std::fprintf(stderr,
               "\n  CPU per agent-step (all threads): median %.3g us [min %.3g, max %.3g]; "
               "step %.3g ms; peak RSS %.0f MB; load %s -> %s\n",
               sc.median, sc.min, sc.max, ss.median, sp.max, load_start.c_str(), load_end.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int status = parse(argc, argv, o);
  if (status >= 0) return status;
  try {
    return o.use_float ? run<float>(o) : run<double>(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "iapf_swarm_bench: %s\n", e.what());
    return 1;
  }
}
