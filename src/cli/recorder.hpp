// Records a run into DIR/trajectories.csv and DIR/obstacles.csv (columns: csv_writer.hpp). Both
// files are written as NAME.tmp and renamed together by commit(): after a failed or interrupted
// run neither final file exists (open() also removes final files an earlier run left in DIR, so
// a stale result can never be mistaken for this run's).
#pragma once

#include <iapf/simulator.hpp>
#include <string>
#include <vector>

#include "csv_writer.hpp"

namespace iapf::cli {

const char* shape_name(ObstacleShape s) noexcept;

class Recorder {
 public:
  /// Creates both temporaries in `dir` (which must exist) and writes the headers. false: error().
  bool open(const std::string& dir);
  /// Appends the simulator's current state: one row per UAV; one per moving obstacle (static
  /// obstacles only on the first call).
  void record(const Simulator<double>& sim);
  bool failed() const noexcept { return trajectories_.failed() || obstacles_.failed(); }
  std::string error() const;
  /// Renames both temporaries, or neither. false: error(); nothing is left behind.
  bool commit();
  /// Removes the temporaries; returns the paths removed.
  std::vector<std::string> discard();

  const CsvFile& trajectories() const noexcept { return trajectories_; }
  const CsvFile& obstacles() const noexcept { return obstacles_; }
  std::size_t records() const noexcept { return records_; }

 private:
  CsvFile trajectories_, obstacles_;
  std::string error_;
  std::size_t records_ = 0;
};

}  // namespace iapf::cli
