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
// Numbers are printed with 9 significant digits (like printf %.9g) via std::to_chars: ample for
// positions to a micrometre at 1 km; non-finite values print as inf, -inf or nan.
#pragma once

#include <cstdio>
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

  /// Creates final_path + ".tmp". false: see error().
  bool open(const std::string& final_path);

  void field(double v);
  void field(long long v);
  void field(std::string_view text);  ///< written as is: callers pass plain words
  void empty_field();
  void end_row();
  /// Writes a whole header line, e.g. "t,uav,x".
  void header(std::string_view names);

  /// Flushes, closes and renames. false: see error(); the temporary is then removed.
  bool commit();
  /// Closes and removes the temporary (idempotent). Returns the path removed, or "" if none.
  std::string discard();

  bool failed() const noexcept { return failed_; }
  const std::string& error() const noexcept { return error_; }
  const std::string& temp_path() const noexcept { return temp_path_; }
  const std::string& final_path() const noexcept { return final_path_; }
  unsigned long long rows() const noexcept { return rows_; }

 private:
  void reserve(std::size_t n) {
    if (used_ + n > buffer_.size()) flush();
  }
  void separator() {
    if (!row_start_) buffer_[used_++] = ',';
    row_start_ = false;
  }
  void flush();
  void fail(const std::string& what);

  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  bool row_start_ = true;
  bool failed_ = false;
  bool committed_ = false;
  unsigned long long rows_ = 0;
  std::string final_path_, temp_path_, error_;
};

}  // namespace iapf::cli
