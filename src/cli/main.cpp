// iapf_sim: YAML scenario in, CSV trajectories out, summary on stdout.
//
// Data flows one way: YAML -> iapf::Scenario (scenario_yaml) -> iapf::Simulator -> recorded
// states and metrics (recorder, csv_writer) -> summary (summary, summary_json). This file holds the
// command line and the orchestration; it computes no physics.
//
// Exit status: 0 run completed; 1 runtime failure (output cannot be written, internal error);
// 2 bad command line or invalid scenario; 3 --check failed; 128 + signal when interrupted
// (130 for SIGINT, 143 for SIGTERM; every catchable signal, output_dir.hpp).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iapf/sim/simulator.hpp>
#include <iapf/version.hpp>
#include <new>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "fcl_backend.hpp"
#include "output_dir.hpp"
#include "progress.hpp"
#include "recorder.hpp"
#include "scenario_yaml.hpp"
#include "suggest.hpp"
#include "summary.hpp"
#include "summary_json.hpp"
#include "text.hpp"

namespace {

using namespace iapf;
using namespace iapf::cli;

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitCheckFailed = 3;

constexpr const char* kUsage =
    R"(Usage: iapf_sim SCENARIO.yaml [options]

Simulates the multi-UAV formation described by SCENARIO.yaml, writes DIR/trajectories.csv,
DIR/obstacles.csv, DIR/metrics.csv, DIR/pairs.csv and DIR/summary.json (docs/metrics.md), and
prints a summary on stdout.

Options:
  --out DIR              output directory, created with its parents (default: out/<scenario name>)
  --algorithm NAME       A1, A2, A3, A4 or classic_apf, iapf, ref27, iapf_consensus (the
                         paper's), or robust, a3_static_repulsion (ours, docs/model.md)
                         (overrides `algorithm`)
  --duration S           maximum simulated time in s (overrides time.duration)
  --dt S                 integration step in s (overrides time.dt)
  --record-interval S    time between recorded rows in s, 0 = every step
                         (overrides time.record_interval)
  --set KEY.PATH=VALUE   override one key of the scenario, e.g.
                         --set controller.scales.length_unit=10 or --set uavs[0].position=[0,0,10]
                         (repeatable; applied before the options above)
  --threads N            threads stepping the UAVs, N >= 0; 0 = all hardware threads
                         (default 0); a scene of at most 64 UAVs and 768 obstacles runs on
                         one. Never changes any output: results are bit-identical whatever N
  --pairs MODE           rows of pairs.csv at every recorded time: all (every UAV pair),
                         linked (only graph edges, a_ab > 0 or a_ba > 0), none (header only)
                         or auto (default: all with at most 16 UAVs, else linked)
  --max-output-size SIZE refuse (exit 2) a run whose output files are estimated, before it
                         starts, to exceed SIZE bytes: a number with an optional K, M, G or
                         T suffix (powers of 1024), 0 = no limit (default 10G)
  --check                exit with status 3 unless every UAV arrived, the minimum separation is
                         at least safety.uav_separation, no UAV touched an obstacle (at a step
                         or between two: each step's swept segment is checked), no UAV was
                         trapped (metrics.trapped_window) or frozen, and every value stayed
                         finite
  --durable              fsync the five files before they replace an earlier run's, and the
                         folder after (safe against power loss; costs ~10-30 ms of waiting
                         per run on a virtual disk; default: safe against the run's own end)
  --quiet                no progress line
  --progress             show the progress line even when stderr is not a terminal
  -h, --help             show this help and exit
  --version              show the version and exit
Options take their value as the next argument or after '=' (--dt=0.01).

Exit status:
  0    the run completed (a UAV that did not arrive is a result, not an error)
  1    runtime failure, e.g. the output directory cannot be written or a worker thread
       cannot be started (too many --threads for ulimit -u or -v)
  2    bad command line or invalid scenario; every problem is listed as
       FILE:LINE:COL: error: KEY.PATH: what was expected
  3    --check failed
  128+N interrupted by signal N (130: SIGINT, 143: SIGTERM; 129: SIGHUP, 131: SIGQUIT,
       141: SIGPIPE); a second signal ends the run at once

Output safety: the five files replace an earlier run's only when all five are written out
(with --durable: and on disk), so a failed or interrupted run (any signal but SIGKILL, a
full disk, ulimit -f) leaves the earlier results as they were and no temporary file. One
run at a time writes into DIR: a second fails at once (the lock DIR/.iapf_sim.lock, released
when the run ends, even by SIGKILL). Temporaries are created exclusively, never through a
symbolic link; one left by a killed run is removed.
)";

volatile std::sig_atomic_t g_signal = 0;

/// First termination signal: noted, so that the run stops at the end of the step, removes its
/// temporaries and exits 128 + signal. A second one ends the process at once, still without
/// leaving a temporary behind (cleanup_registered() is async-signal-safe).
extern "C" void on_signal(int sig) {
  if (g_signal == 0) {
    g_signal = sig;
    return;
  }
  cleanup_registered();
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
  raise(sig);  // blocked inside the handler: delivered, with the default action, on return
}

/// A fault or an abort (a bug): remove the temporaries, then die of the same signal.
extern "C" void on_fatal_signal(int sig) {
  cleanup_registered();
  raise(sig);  // SA_RESETHAND: the default action, on return
}

/// Every signal whose default action ends the process, but SIGKILL and SIGSTOP (which cannot be
/// caught): none leaves a temporary file behind. SIGXFSZ (ulimit -f) is ignored instead, so that
/// the write fails with EFBIG and is reported like a full disk.
void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGALRM, SIGUSR1, SIGUSR2, SIGXCPU,
                  SIGVTALRM, SIGPROF})
    sigaction(sig, &sa, nullptr);
  struct sigaction fatal {};
  fatal.sa_handler = on_fatal_signal;
  sigemptyset(&fatal.sa_mask);
  fatal.sa_flags = SA_RESETHAND;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS})
    sigaction(sig, &fatal, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGXFSZ, &ignore, nullptr);
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGHUP: return "SIGHUP";
    case SIGINT: return "SIGINT";
    case SIGQUIT: return "SIGQUIT";
    case SIGTERM: return "SIGTERM";
    case SIGPIPE: return "SIGPIPE";
    case SIGALRM: return "SIGALRM";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGXCPU: return "SIGXCPU";
    case SIGVTALRM: return "SIGVTALRM";
    case SIGPROF: return "SIGPROF";
    default: return "a signal";
  }
}

struct Options {
  std::string scenario;
  std::optional<std::string> out;
  std::vector<Override>
      overrides;  ///< --set, then --algorithm, --duration, --dt, --record-interval
  bool quiet = false;
  bool progress = false;
  bool check = false;
  bool durable = false;  ///< --durable: fsync the outputs before replacing earlier ones
  unsigned threads = 0;  ///< --threads: SimulatorOptions::threads (0: all hardware threads)
  PairsMode pairs = PairsMode::automatic;
  double max_output_bytes = 10.0 * (1ull << 30);  ///< --max-output-size; 0: no limit
};

constexpr unsigned long kMaxThreads = 1024;  ///< --threads above this is a usage error
constexpr std::size_t kMaxErrorsShown = 100;  ///< scenario errors listed; the rest are counted

int usage_error(const std::string& message) {
  std::fprintf(stderr, "iapf_sim: error: %s\nTry 'iapf_sim --help'.\n", message.c_str());
  return kExitBadInput;
}

bool is_number(const std::string& s) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return b != e && r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

/// --threads: a plain decimal integer in [0, kMaxThreads].
bool parse_threads(const std::string& s, unsigned& threads) {
  unsigned long v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, v);
  if (b == e || r.ec != std::errc() || r.ptr != e || v > kMaxThreads) return false;
  threads = static_cast<unsigned>(v);
  return true;
}

/// --max-output-size: a finite number >= 0 with an optional K, M, G or T suffix (x 1024^k).
bool parse_size(const std::string& s, double& bytes) {
  std::string digits = s;
  double scale = 1;
  if (!digits.empty()) {
    const char* const suffixes = "KMGT";
    const char* at = std::strchr(suffixes, std::toupper(static_cast<unsigned char>(digits.back())));
    if (at && *at) {
      scale = std::pow(1024.0, static_cast<double>(at - suffixes + 1));
      digits.pop_back();
    }
  }
  if (!is_number(digits)) return false;
  const double v = std::stod(digits) * scale;
  if (!(v >= 0) || !std::isfinite(v)) return false;
  bytes = v;
  return true;
}

/// "12.3 GiB" and the like.
std::string human_bytes(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (b >= 1024 && u < 5) {
    b /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", b, units[u]);
  return buf;
}

/// A --max-output-size value at least b: "120M", "94G".
std::string suggested_size(double b) {
  const double mib = std::ceil(b / (1 << 20));
  if (mib <= 1024) return std::to_string(static_cast<unsigned long long>(mib)) + "M";
  return std::to_string(static_cast<unsigned long long>(std::ceil(b / (1 << 30)))) + "G";
}

/// The output files' size, estimated before the run from the rows it can write at most (every
/// step to time.duration, no early stop) and typical row lengths (9 significant digits).
struct OutputEstimate {
  double records = 0;
  double trajectories = 0, obstacles = 0, metrics = 0, pairs = 0;
  double total() const { return trajectories + obstacles + metrics + pairs; }
};

OutputEstimate estimate_output(const Sim& sim, std::size_t every, PairsMode mode) {
  const Scenario<double>& sc = sim.scenario();
  const double n = static_cast<double>(sc.size());
  const double steps = std::ceil(sc.duration / sc.dt);
  OutputEstimate e;
  e.records = std::floor(steps / static_cast<double>(every)) + 2;  // t = 0 and the final step
  double moving = 0;
  for (const ObstacleTrack<double>& t : sc.obstacles) moving += t.moving ? 1 : 0;
  double pair_rows = 0;
  switch (resolve(mode, sc.size())) {
    case PairsMode::all: pair_rows = n * (n - 1) / 2; break;
    case PairsMode::linked: pair_rows = static_cast<double>(sim.metrics().edges().size()); break;
    default: break;
  }
  constexpr double kTrajectoryRow = 130, kObstacleRow = 110, kMetricsRow = 130, kPairRow = 110;
  e.trajectories = e.records * n * kTrajectoryRow;
  e.obstacles = (static_cast<double>(sc.obstacles.size()) + e.records * moving) * kObstacleRow;
  e.metrics = e.records * kMetricsRow;
  e.pairs = e.records * pair_rows * kPairRow;
  return e;
}

/// Parses argv. Returns -1 to go on, else the exit status (help, version, usage error).
int parse_args(int argc, char** argv, Options& opt) {
  const std::vector<std::string> value_flags = {
      "--out", "--algorithm", "--duration", "--dt", "--record-interval",
      "--set", "--threads",   "--pairs", "--max-output-size"};
  const std::vector<std::string> bool_flags = {"--quiet", "--progress", "--check",
                                               "--durable", "--help", "--version"};
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& a : args) {  // --help and --version win over everything else
    if (a == "--") break;
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    }
    if (a == "--version") {
      std::printf("iapf_sim %s\n", IAPF_VERSION_STRING);
      return kExitOk;
    }
  }
  std::vector<std::string> positional;
  std::vector<Override> specific;  // applied after every --set
  bool only_positional = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (only_positional || a.size() < 2 || a[0] != '-') {
      positional.push_back(a);
      continue;
    }
    if (a == "--") {
      only_positional = true;
      continue;
    }
    std::string name = a;
    std::optional<std::string> value;
    const std::size_t eq = a.find('=');
    if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
    }
    const bool takes_value =
        std::find(value_flags.begin(), value_flags.end(), name) != value_flags.end();
    const bool is_bool = std::find(bool_flags.begin(), bool_flags.end(), name) != bool_flags.end();
    if (!takes_value && !is_bool) {
      std::vector<std::string> all = value_flags;
      all.insert(all.end(), bool_flags.begin(), bool_flags.end());
      const std::string near = closest_match(name, all);
      return usage_error("unknown option '" + name + "'" +
                         (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    if (is_bool) {
      if (value) return usage_error(name + " takes no value, got '" + *value + "'");
      if (name == "--quiet") opt.quiet = true;
      if (name == "--progress") opt.progress = true;
      if (name == "--check") opt.check = true;
      if (name == "--durable") opt.durable = true;
      continue;
    }
    if (!value) {
      if (i + 1 >= args.size()) return usage_error(name + ": expected a value after it");
      value = args[++i];
    }
    const std::string& v = *value;
    if (name == "--out") {
      if (v.empty()) return usage_error("--out: expected a directory, got an empty string");
      opt.out = v;
    } else if (name == "--set") {
      Override o;
      std::string err;
      if (!parse_override(v, o, err)) return usage_error("--set: " + err);
      opt.overrides.push_back(o);
    } else if (name == "--threads") {
      if (!parse_threads(v, opt.threads))
        return usage_error("--threads: expected an integer from 0 to " +
                           std::to_string(kMaxThreads) + " (0: all hardware threads), got '" + v +
                           "'");
    } else if (name == "--max-output-size") {
      if (!parse_size(v, opt.max_output_bytes))
        return usage_error("--max-output-size: expected a size in bytes such as 500M, 20G or 0 "
                           "(no limit), got '" + v + "'");
    } else if (name == "--pairs") {
      if (!parse_pairs_mode(v, opt.pairs)) {
        const std::vector<std::string> modes = {"all", "linked", "none", "auto"};
        const std::string near = closest_match(v, modes);
        return usage_error("--pairs: expected " + join_alternatives(modes) + ", got '" + v + "'" +
                           (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
    } else if (name == "--algorithm") {
      Algorithm a{};
      if (!parse_algorithm(v, a)) {
        const std::vector<std::string> names = {
            "A1",    "A2",           "A3",     "A4", "classic_apf", "iapf", "ref27",
            "iapf_consensus", "robust", "a3_static_repulsion", "ref27_static_repulsion"};
        const std::string near = closest_match(v, names);
        return usage_error("--algorithm: expected " + join_alternatives(names) + ", got '" + v +
                           "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
      specific.push_back({"algorithm", v, "--algorithm " + v, false});
    } else {  // --duration, --dt, --record-interval: seconds
      if (!is_number(v))
        return usage_error(name + ": expected a number of seconds, got '" + v + "'");
      const std::string key = name == "--duration" ? "time.duration"
                              : name == "--dt"     ? "time.dt"
                                                   : "time.record_interval";
      specific.push_back({key, v, name + " " + v, true});
    }
  }
  if (positional.empty()) return usage_error("no scenario file given");
  if (positional.size() > 1)
    return usage_error("expected one scenario file, got " + std::to_string(positional.size()) +
                       " arguments: '" + positional[0] + "', '" + positional[1] + "'" +
                       (positional.size() > 2 ? ", ..." : ""));
  if (opt.quiet && opt.progress) return usage_error("--quiet and --progress exclude each other");
  opt.scenario = positional[0];
  opt.overrides.insert(opt.overrides.end(), specific.begin(), specific.end());
  return -1;
}

/// The scenario name as one safe path component for the default output directory.
std::string directory_name(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    s += ok ? c : '_';
  }
  if (s.empty() || s == "." || s == "..") s = "scenario";
  return s;
}

/// Steps between recorded rows (rows.hpp), with a note when record_interval is not a multiple
/// of dt.
std::size_t record_every_noted(const Scenario<double>& sc) {
  bool exact = true;
  const std::size_t r = record_every(sc, &exact);
  if (!exact)
    std::fprintf(stderr,
                 "iapf_sim: note: time.record_interval %g s is not a multiple of time.dt %g s; "
                 "recording every %zu step%s (%g s)\n",
                 sc.record_interval, sc.dt, r, r == 1 ? "" : "s", static_cast<double>(r) * sc.dt);
  return r;
}

void report_removed(const std::vector<std::string>& removed) {
  for (const std::string& p : removed) std::fprintf(stderr, "iapf_sim: removed %s\n", p.c_str());
}

int run(int argc, char** argv) {
  Options opt;
  if (const int status = parse_args(argc, argv, opt); status >= 0) return status;
  install_signal_handlers();

  // 1. YAML -> Scenario, validated; every problem at once.
  LoadResult loaded = load_scenario(opt.scenario, opt.overrides);
  if (!loaded.errors.empty()) {
    // The first kMaxErrorsShown, then a count: 200 000 errors printed 200 001 lines.
    const std::size_t n = loaded.errors.size();
    const std::size_t shown = std::min(n, kMaxErrorsShown);
    for (std::size_t k = 0; k < shown; ++k)
      std::fprintf(stderr, "%s\n", format(loaded.errors[k]).c_str());
    if (n > shown)
      std::fprintf(stderr, "iapf_sim: ... and %zu more error%s (only the first %zu are shown)\n",
                   n - shown, n - shown == 1 ? "" : "s", shown);
    std::fprintf(stderr, "iapf_sim: %zu error%s in %s; nothing was simulated\n", n,
                 n == 1 ? "" : "s", terminal_text(opt.scenario).c_str());
    return kExitBadInput;
  }

  // The FCL backend is a module of its own, opened only when asked for (fcl_backend.hpp).
  if (loaded.scenario.distance_backend == DistanceBackend::fcl) {
    if (const std::string why = load_fcl_backend(); !why.empty()) {
      std::fprintf(stderr,
                   "iapf_sim: error: %s sets controller.distance_backend: fcl, but the FCL "
                   "backend module cannot be loaded (%s); build or install the target "
                   "iapf_fcl_backend, set IAPF_FCL_BACKEND to its path, or use "
                   "distance_backend: closed_form (the same surface points to rounding)\n",
                   terminal_text(opt.scenario).c_str(), terminal_text(why).c_str());
      return kExitRuntime;
    }
  }

  // 2. Scenario -> Simulator (validates again; cannot fail after load_scenario, but say so).
  std::optional<Sim> sim;
  const std::size_t uav_count = loaded.scenario.uavs.size();
  try {
    SimulatorOptions options;
    options.threads = opt.threads;
    sim.emplace(std::move(loaded.scenario), options);
  } catch (const ScenarioError& e) {
    for (const ConfigIssue& i : e.issues())
      std::fprintf(stderr, "%s: error: %s: %s\n", opt.scenario.c_str(), i.path.c_str(),
                   i.message.c_str());
    return kExitBadInput;
  } catch (const std::system_error& e) {  // a worker thread could not be started
    std::fprintf(stderr,
                 "iapf_sim: error: cannot start the worker threads (--threads %u): %s; try "
                 "fewer threads (e.g. --threads 1), or raise the process limits (ulimit -u, "
                 "ulimit -v)\n",
                 opt.threads, e.code().message().c_str());
    return kExitRuntime;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "iapf_sim: error: out of memory while setting up the simulation (%zu UAVs, "
                 "--threads %u)\n",
                 uav_count, opt.threads);
    return kExitRuntime;
  }
  const Scenario<double>& sc = sim->scenario();
  if (g_signal) {  // while loading or setting up: nothing was created yet
    std::fprintf(stderr, "iapf_sim: interrupted (%s) before the run; no output written\n",
                 signal_name(g_signal));
    return 128 + g_signal;
  }

  // The output's size, before anything is written: --pairs all with 100 000 UAVs wrote 50 GB in
  // five minutes, unannounced (issue 13, item 6).
  const std::size_t every = record_every_noted(sc);
  const OutputEstimate size = estimate_output(*sim, every, opt.pairs);
  if (opt.max_output_bytes > 0 && size.total() > opt.max_output_bytes) {
    std::fprintf(stderr,
                 "iapf_sim: error: the output would be about %s (up to %.4g recorded times: "
                 "trajectories.csv %s, pairs.csv %s, obstacles.csv %s, metrics.csv %s), above "
                 "--max-output-size %s; record less often (--record-interval), write fewer pairs "
                 "(--pairs linked or none), shorten time.duration, or raise the limit "
                 "(--max-output-size %s, 0 = no limit); nothing was simulated\n",
                 human_bytes(size.total()).c_str(), size.records,
                 human_bytes(size.trajectories).c_str(), human_bytes(size.pairs).c_str(),
                 human_bytes(size.obstacles).c_str(), human_bytes(size.metrics).c_str(),
                 human_bytes(opt.max_output_bytes).c_str(),
                 suggested_size(size.total() * 1.1).c_str());
    return kExitBadInput;
  }

  // 3. Output directory, its lock and the temporaries, before any simulation work.
  const std::string dir = opt.out ? *opt.out : "out/" + directory_name(sc.name);
  {
    std::error_code ec;
    if (std::filesystem::is_symlink(dir, ec) && !std::filesystem::exists(dir, ec)) {
      std::fprintf(stderr,
                   "iapf_sim: error: cannot use the output directory %s: it is a symbolic link "
                   "to %s, which does not exist\n",
                   dir.c_str(), std::filesystem::read_symlink(dir, ec).string().c_str());
      return kExitRuntime;
    }
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) {
      std::fprintf(stderr, "iapf_sim: error: cannot create the output directory %s: %s\n",
                   dir.c_str(), ec ? ec.message().c_str() : "a file of that name exists");
      return kExitRuntime;
    }
  }
  OutputLock lock;  // before the recorder: released after its temporaries are gone
  if (!lock.acquire(dir)) {
    std::fprintf(stderr, "iapf_sim: error: %s\n", lock.error().c_str());
    return kExitRuntime;
  }
  Recorder recorder;
  const bool opened = recorder.open(dir, opt.pairs);
  for (const std::string& p : recorder.stale_removed())
    std::fprintf(stderr, "iapf_sim: note: removed %s, left by an interrupted run\n", p.c_str());
  if (!opened) {
    std::fprintf(stderr, "iapf_sim: error: %s\n", recorder.error().c_str());
    report_removed(recorder.discard());
    return kExitRuntime;
  }

  // 4. Simulate, recording at t = 0, every `every` steps, and at the final step.
  if (sc.duration / sc.dt > 1e9)
    std::fprintf(stderr,
                 "iapf_sim: note: up to %.3g steps (time.duration / time.dt); Ctrl-C stops the "
                 "run cleanly\n",
                 sc.duration / sc.dt);
  Progress progress(!opt.quiet && (opt.progress || Progress::stderr_is_terminal()), sc.duration);
  const auto wall_start = std::chrono::steady_clock::now();
  run_recorded(
      *sim, every, [&] { recorder.record(*sim); },
      [&] { return !g_signal && !recorder.failed(); },
      [&] { progress.update(sim->time(), sim->step_count()); });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  progress.clear();

  if (!g_signal) recorder.write_summary(summary_json(*sim, opt.scenario));
  // A signal that arrives from here on is noted and acted on after commit(): the commit, once
  // begun, completes (a second signal still ends the process at once, leaving no temporary).
  if (g_signal || !recorder.commit(opt.durable)) {
    const int sig = g_signal;
    if (sig)
      std::fprintf(stderr,
                   "iapf_sim: interrupted (%s) at t = %g s; no output written (the earlier "
                   "results in %s, if any, are unchanged)\n",
                   signal_name(sig), sim->time(), dir.c_str());
    else
      std::fprintf(stderr,
                   "iapf_sim: error: %s; no output written (the earlier results in %s, if any, "
                   "are unchanged)\n",
                   recorder.error().c_str(), dir.c_str());
    report_removed(recorder.discard());
    return sig ? 128 + sig : kExitRuntime;
  }
  lock.release();

  // 5. Summary.
  RunReport report;
  report.scenario_file = opt.scenario;
  report.wall_seconds = wall;
  const auto rows = [](unsigned long long n) {
    return " (" + std::to_string(n) + (n == 1 ? " row)" : " rows)");
  };
  report.outputs.push_back(recorder.trajectories().final_path() +
                           rows(recorder.trajectories().rows()));
  report.outputs.push_back(recorder.obstacles().final_path() + rows(recorder.obstacles().rows()));
  report.outputs.push_back(recorder.metrics().final_path() + rows(recorder.metrics().rows()));
  report.outputs.push_back(recorder.pairs().final_path() + rows(recorder.pairs().rows()));
  report.outputs.push_back(recorder.summary().final_path());
  print_summary(stdout, *sim, report, opt.check);
  std::fflush(stdout);
  if (g_signal) return 128 + g_signal;  // e.g. SIGPIPE: stdout closed; the results are written
  if (opt.check && !check_failures(*sim).empty()) return kExitCheckFailed;
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "iapf_sim: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "iapf_sim: internal error\n");
  }
  return kExitRuntime;
}
