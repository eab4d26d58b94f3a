// Fast buffered CSV output, written to NAME.tmp and renamed to NAME only on success.
//
// trajectories.csv: one row per UAV per recorded step.
//   t               simulated time [s] (step count x dt, no accumulated drift)
//   uav             UAV id, 1-based (UAV k of the scenario's `uavs` list has id k + 1)
//   x, y, z         position x_ui [m]
//   vx, vy, vz      velocity v_ui [m/s]
//   ux, uy, uz      control input u_ui [m/s^2] the controller computed from this state (Eq. 27,
//                   saturated at controller.max_acceleration); it acts over the next step
//   speed           |v_ui| [m/s]
//   dist_to_target  |x_ui - x_t| [m]
//   barrier         1 when the UAV is inside a +infinity region of a field at this step (closer
//                   than repulsive.d_min to an obstacle surface, or than inter_uav.d_min to a
//                   UAV with inner_region: barrier), else 0
// Rows are recorded at t = 0, every round(record_interval / dt) steps (every step when
// record_interval is 0), and always at the final step.
//
// obstacles.csv: one row per obstacle per recorded time.
//   t               simulated time [s]
//   obstacle        0-based index into the scenario's `obstacles` list (as in "obstacles[2]")
//   type            sphere, cylinder or hemisphere
//   x, y, z         position [m]: sphere centre, or centre of the base disk (cylinder, hemisphere)
//   vx, vy, vz      velocity [m/s]
//   radius          [m]
//   height          [m], cylinders only; empty for other shapes
// A static obstacle has a single row, at t = 0; a moving one a row at every recorded time.
//
// metrics.csv: one row per recorded time (the library's FormationMetrics::instant() and
// lyapunov(); definitions in docs/metrics.md).
//   t                   simulated time [s]
//   max_formation_error max over graph edges of ||x_hat_i - x_hat_j|| (Eq. 30, first line) [m]
//   max_velocity_error  max over graph edges of ||v_hat_i - v_hat_j|| (Eq. 30, second line) [m/s]
//   min_separation      smallest distance between two UAVs now [m] (inf with one UAV)
//   min_clearance       smallest signed distance UAV - obstacle surface now [m] (inf: no obstacle)
//   lyapunov            V(t) of Eq. 38 = the sum of the four terms below (inf inside d_omin)
//   lyapunov_kinetic    1/2 v_hat^T v_hat [m^2/s^2]
//   lyapunov_consensus  1/2 gamma1 x_hat^T L x_hat
//   lyapunov_repulsive  gamma3 sum_i sum_o U_uopi (Eq. 16)
//   lyapunov_inter_uav  1/2 gamma3 sum_i sum_j U_uij (Eq. 21)
//
// pairs.csv: one row per unordered UAV pair (uav_a < uav_b) per recorded time (Fig. 5).
//   t                          simulated time [s]
//   uav_a, uav_b               UAV ids, 1-based
//   linked                     1 when a_ab > 0 or a_ba > 0 (a graph edge), else 0
//   distance                   ||x_a - x_b|| [m]
//   expected_distance          ||x'_a - x'_b|| from the formation offsets [m]
//   height_difference          z_a - z_b [m] (signed)
//   expected_height_difference z'_a - z'_b [m]
//   formation_error            ||x_hat_a - x_hat_b|| [m] (every pair, linked or not)
//   velocity_error             ||v_hat_a - v_hat_b|| [m/s]
//
// Numbers are printed with 9 significant digits (printf's %.9g, number_format.hpp): ample for
// positions to a micrometre at 1 km; non-finite values print as inf, -inf or nan.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace iapf::cli {

/// A CSV file being written: fields are appended to a large in-memory buffer that goes to disk
/// in big blocks. Everything goes to `final_path + ".tmp"`; commit() renames it to final_path.
/// Destroying an uncommitted file removes the temporary.
class CsvFile {
 public:
  CsvFile() = default;
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;
  ~CsvFile();

  /// Creates final_path + ".tmp" exclusively (O_CREAT | O_EXCL | O_NOFOLLOW). One left over from
  /// a killed run, or a symlink planted under that name, is unlinked first (never followed) and
  /// stale_removed() says so; a directory of that name is an error. The caller must hold the
  /// directory's OutputLock, which proves no live run owns an existing temporary. false: error().
  bool open(const std::string& final_path);
  bool stale_removed() const noexcept { return stale_removed_; }

  void field(double v);
  void field(long long v);
  void field(std::string_view text);  ///< written as is: callers pass plain words
  /// Raw text, no separator and no row accounting (for a non-CSV file such as summary.json).
  void text(std::string_view text);
  void empty_field();
  void end_row();
  /// Writes a whole header line, e.g. "t,uav,x".
  void header(std::string_view names);

  /// Flushes, closes and renames. false: see error(); the temporary is then removed.
  bool commit();  ///< finish() then publish(); discards the temporary on failure
  /// Writes out the buffer and closes the temporary file (nothing is renamed yet). `durable`:
  /// fsync() it first, so that it is on disk before it replaces an earlier result (power loss);
  /// without, it is safe against the process's own end (a signal, a crash, a full disk) only.
  bool finish(bool durable = false);
  /// Renames the finished temporary file to its final name.
  bool publish();
  /// Closes and removes the temporary (idempotent). Returns the path removed, or "" if none.
  std::string discard();

  bool failed() const noexcept { return failed_; }
  const std::string& error() const noexcept { return error_; }
  const std::string& temp_path() const noexcept { return temp_path_; }
  const std::string& final_path() const noexcept { return final_path_; }
  unsigned long long rows() const noexcept { return rows_; }

 private:
  void reserve(std::size_t n) {
    if (used_ + n > capacity_) flush();
  }
  void separator() {
    if (!row_start_) buffer_[used_++] = ',';
    row_start_ = false;
  }
  void flush();
  void fail(const std::string& what);

  std::FILE* file_ = nullptr;
  // Not a std::vector: resize() would zero the whole buffer, 1 MiB per file, which cost the
  // diamond's run ~4 ms of page faults for ~100 KB of output. new char[] leaves the pages
  // untouched until written.
  std::unique_ptr<char[]> buffer_;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
  bool row_start_ = true;
  bool failed_ = false;
  bool committed_ = false;
  bool stale_removed_ = false;
  unsigned long long rows_ = 0;
  std::string final_path_, temp_path_, error_;
};

}  // namespace iapf::cli
