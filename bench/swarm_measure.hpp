// Measurement helpers shared by iapf_swarm_bench and the RVO2-3D driver, so that both report
// the same quantities computed the same way: wall time (steady_clock), CPU time of ALL the
// process's threads (CLOCK_PROCESS_CPUTIME_ID: worker threads, OpenMP threads and spinning
// included, which is what the machine actually spends), peak and current resident memory, and a
// distribution-free summary of repetitions (median, min, max, 95 % interval of the median from
// order statistics). Standard C++ and POSIX only: the RVO2 driver includes nothing of iapf.
#pragma once

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace iapf_bench {

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// CPU time [s] of every thread of this process, user + system. Not getrusage(RUSAGE_SELF) of one
/// thread, nor std::clock() of the caller: with a thread pool the caller's thread is only part of
/// the work (that was the old benchmark's CPU column).
inline double process_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return std::nan("");
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// A field of /proc/self/status in MB ("VmHWM", "VmRSS"); NaN where there is no such file.
inline double proc_status_mb(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return std::nan("");
  char line[256];
  double kb = std::nan("");
  const std::size_t len = std::strlen(key);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, len) == 0 && line[len] == ':') {
      kb = std::strtod(line + len + 1, nullptr);
      break;
    }
  std::fclose(f);
  return kb / 1024.0;
}

/// Peak resident memory [MB] since the process started or since the last reset_peak_rss():
/// VmHWM, falling back to getrusage's ru_maxrss (process lifetime only).
inline double peak_rss_mb() {
  const double hwm = proc_status_mb("VmHWM");
  if (!std::isnan(hwm)) return hwm;
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return std::nan("");
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // kB on Linux
}

inline double current_rss_mb() { return proc_status_mb("VmRSS"); }

/// Resets the peak (VmHWM) to the current resident size (Linux >= 4.0: "5" > clear_refs), so that
/// each repetition reports its own peak. false when the kernel does not allow it: the peak is then
/// the process's since its start (reported as such).
inline bool reset_peak_rss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool ok = std::fputs("5", f) >= 0;
  return (std::fclose(f) == 0) && ok;
}

/// Median, extremes and a distribution-free 95 % interval of the median: the order statistics
/// x(j) and x(n + 1 - j) with the largest j such that P(Binomial(n, 1/2) < j) <= 2.5 %; their
/// coverage is 1 - 2 P(B < j) >= 95 %. Needs n >= 6 (below that no pair of order statistics
/// covers 95 %): has_interval false then.
struct Summary {
  std::size_t n = 0;
  double median = std::nan(""), min = std::nan(""), max = std::nan("");
  bool has_interval = false;
  double lo = std::nan(""), hi = std::nan(""), coverage = std::nan("");
};

inline Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.min = v.front();
  s.max = v.back();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  // P(B < j) for B ~ Binomial(n, 1/2), j = 1, 2, ...: cumulative sums of C(n, i) / 2^n.
  double cdf = 0, term = std::pow(0.5, static_cast<double>(n));  // P(B = 0)
  std::size_t best = 0;
  double best_tail = 0;
  for (std::size_t j = 1; j <= n / 2; ++j) {
    cdf += term;  // now P(B <= j - 1) = P(B < j)
    if (cdf > 0.025) break;
    best = j;
    best_tail = cdf;
    term *= static_cast<double>(n - (j - 1)) / static_cast<double>(j);  // P(B = j)
  }
  if (best > 0) {
    s.has_interval = true;
    s.lo = v[best - 1];
    s.hi = v[n - best];
    s.coverage = 1 - 2 * best_tail;
  }
  return s;
}

/// `"name": {"median": .., "min": .., "max": .., "ci95": [lo, hi] | null, "ci_coverage": ..}`
inline std::string summary_json(const char* name, const Summary& s) {
  char buf[512];
  if (s.has_interval)
    std::snprintf(buf, sizeof buf,
                  "\"%s\": {\"median\": %.6g, \"min\": %.6g, \"max\": %.6g, \"ci95\": [%.6g, "
                  "%.6g], \"ci_coverage\": %.4f}",
                  name, s.median, s.min, s.max, s.lo, s.hi, s.coverage);
  else
    std::snprintf(buf, sizeof buf,
                  "\"%s\": {\"median\": %.6g, \"min\": %.6g, \"max\": %.6g, \"ci95\": null}", name,
                  s.median, s.min, s.max);
  return buf;
}

/// One repetition's timed window.
struct RepTiming {
  double wall_s = 0, cpu_s = 0;
};

/// Runs `step` `steps` times and times it: wall and CPU of all threads.
template <class Step>
RepTiming time_steps(std::size_t steps, Step&& step) {
  const double c0 = process_cpu_seconds();
  const double w0 = wall_seconds();
  for (std::size_t s = 0; s < steps; ++s) step();
  const double w1 = wall_seconds();
  const double c1 = process_cpu_seconds();
  return {w1 - w0, c1 - c0};
}

/// Every repetition builds a fresh simulator of the same world, so it must end finite and in
/// the state the first one ended in (`checksum`; `first` keeps repetition 0's). false, after
/// saying why on stderr as `program`, otherwise; `why` is appended to the mismatch message.
inline bool same_end_state(const char* program, unsigned long long rep, bool finite,
                           const char* checksum, std::string& first, const char* why = "") {
  if (!finite) {
    std::fprintf(stderr, "%s: repetition %llu ended in a non-finite state\n", program, rep);
    return false;
  }
  if (rep == 0) {
    first = checksum;
    return true;
  }
  if (first == checksum) return true;
  std::fprintf(stderr,
               "%s: repetition %llu ended in another state than repetition 0 (checksum %s, "
               "not %s)%s\n",
               program, rep, checksum, first.c_str(), why);
  return false;
}

/// Strict unsigned integer parsing for command lines: digits only, no sign, no overflow.
inline bool parse_u64(const char* s, unsigned long long& out) {
  if (!s || !*s) return false;
  for (const char* p = s; *p; ++p)
    if (*p < '0' || *p > '9') return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtoull(s, &end, 10);
  return errno == 0 && end && *end == '\0';
}

/// Strict finite double parsing: the whole string, finite.
inline bool parse_double(const char* s, double& out) {
  if (!s || !*s) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s, &end);
  return errno == 0 && end && *end == '\0' && std::isfinite(out);
}

}  // namespace iapf_bench
