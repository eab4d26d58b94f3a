// Configuration problems found once, up front. Every problem names the key path of the offending
// value (e.g. "uavs[2].target", "controller.repulsive.d_min") so that a loader can point at the
// line it came from; the control step itself never fails.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace iapf {

struct ConfigIssue {
  std::string path;     ///< key path of the offending value, e.g. "controller.repulsive.q"
  std::string message;  ///< what was expected, e.g. "must be in (0, 1), got 1.5"
};

using ConfigIssues = std::vector<ConfigIssue>;

namespace detail {

inline std::string format_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// Collects range checks with uniform messages.
class IssueCollector {
 public:
  explicit IssueCollector(ConfigIssues& out) : out_(out) {}
  void add(std::string path, std::string message) {
    out_.push_back({std::move(path), std::move(message)});
  }
  template <class S>
  void positive(const std::string& path, S v) {
    if (!(std::isfinite(v) && v > S(0)))
      add(path, "must be finite and > 0, got " + format_value(v));
  }
  template <class S>
  void non_negative(const std::string& path, S v) {
    if (!(std::isfinite(v) && v >= S(0)))
      add(path, "must be finite and >= 0, got " + format_value(v));
  }
  template <class S>
  void positive_or_infinite(const std::string& path, S v) {
    if (!(v > S(0))) add(path, "must be > 0 (or .inf), got " + format_value(v));
  }
  template <class S>
  void open_interval(const std::string& path, S v, S lo, S hi) {
    if (!(v > lo && v < hi))
      add(path, "must be in (" + format_value(lo) + ", " + format_value(hi) + "), got " +
                    format_value(v));
  }
  template <class V>
  void finite_vector(const std::string& path, const V& v) {
    if (!v.allFinite()) add(path, "must be a finite 3-vector");
  }

 private:
  ConfigIssues& out_;
};

}  // namespace detail
}  // namespace iapf
