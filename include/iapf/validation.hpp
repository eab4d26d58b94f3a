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

/// The magnitudes validate() accepts (issue 13, item 8). Every positive parameter (a length in
/// m, a time in s, a speed, a gain, a limit) lies in [kMinMagnitude, kMaxMagnitude] in its SI
/// unit, and every coordinate of a position, target, offset or velocity has |x| <= kMaxCoordinate.
/// Why: Eq. 6-27 multiply up to four such values (a gain, e^cap <= e^60 ~ 1e26, a distance and a
/// length unit's inverse), and the window keeps every such product inside float's normal range
/// (1.2e-38, 3.4e38) as well as double's: a gain of 1.8e308 or a length unit of 5e-324 made every
/// term infinite and the command zero. 1e7 m is beyond any local frame (the Earth's radius is
/// 6.4e6 m) and leaves double a resolution of 2e-9 m; the run statistics still flag a UAV whose
/// step rounds away (RunStatistics::FrozenRecord).
inline constexpr double kMinMagnitude = 1e-9;
inline constexpr double kMaxMagnitude = 1e9;
inline constexpr double kMaxCoordinate = 1e7;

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
    else
      within_magnitudes(path, v, "");
  }
  template <class S>
  void non_negative(const std::string& path, S v) {
    if (!(std::isfinite(v) && v >= S(0)))
      add(path, "must be finite and >= 0, got " + format_value(v));
    else if (v > S(0))
      within_magnitudes(path, v, "0 or ");
  }
  template <class S>
  void positive_or_infinite(const std::string& path, S v) {
    if (!(v > S(0)))
      add(path, "must be > 0 (or .inf), got " + format_value(v));
    else if (std::isfinite(v))
      within_magnitudes(path, v, ".inf or ");
  }
  template <class S>
  void open_interval(const std::string& path, S v, S lo, S hi) {
    if (!(v > lo && v < hi))
      add(path, "must be in (" + format_value(lo) + ", " + format_value(hi) + "), got " +
                    format_value(v));
  }
  template <class V>
  void finite_vector(const std::string& path, const V& v) {
    if (!v.allFinite())
      add(path, "must be a finite 3-vector");
    else if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate))
      add(path, "every coordinate must be within +-" + format_value(kMaxCoordinate) +
                    " (validation.hpp, kMaxCoordinate), got " +
                    format_value(static_cast<double>(v.cwiseAbs().maxCoeff())));
  }

 private:
  template <class S>
  void within_magnitudes(const std::string& path, S v, const char* alternative) {
    // Compared in S: a float parameter set to 1e-9 holds 9.99999972e-10, and is at the edge.
    if (!(v >= static_cast<S>(kMinMagnitude) && v <= static_cast<S>(kMaxMagnitude)))
      add(path, std::string("must be ") + alternative + "in [" + format_value(kMinMagnitude) +
                    ", " + format_value(kMaxMagnitude) +
                    "] (the range the controller computes with; validation.hpp), got " +
                    format_value(static_cast<double>(v)));
  }
  ConfigIssues& out_;
};

}  // namespace detail
}  // namespace iapf
