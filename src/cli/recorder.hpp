// Records a run into DIR: trajectories.csv, obstacles.csv, metrics.csv and pairs.csv (columns:
// csv_writer.hpp) at every recorded time, and summary.json once at the end (summary_json.hpp).
// Every file is written as NAME.tmp (created exclusively, never through a link) and all are renamed
// together by commit(), only once every one is written out and on disk: a failed or interrupted
// run leaves an earlier run's complete results in DIR as they were, and none of its own.
// trajectories.csv is removed first and renamed last, so it marks a complete result. The caller
// holds DIR's OutputLock for the whole run (output_dir.hpp).
#pragma once

#include <iapf/sim/simulator.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "csv_writer.hpp"
#include "fcl_backend.hpp"
#include "rows.hpp"  // PairsMode, the columns and rows of every table

namespace iapf::cli {
class Recorder {
 public:
  /// Creates every temporary in `dir` (which must exist) and writes the headers. false: error().
  /// Refuses a final name that exists as a directory or another non-file. stale_removed() lists
  /// the temporaries a killed run had left (removed and created afresh).
  /// `pairs` selects the rows of pairs.csv (resolved against the run's UAV count in record()).
  bool open(const std::string& dir, PairsMode pairs = PairsMode::all);
  /// Appends the simulator's current state: one row per UAV; one per moving obstacle (static
  /// obstacles only on the first call); one metrics row; one row per UAV pair of the PairsMode.
  /// Costs O(n + moving obstacles + edges + pair rows), with the simulator's proximity and
  /// broadphase Lyapunov evaluation: no all-pairs work.
  void record(const Sim& sim);
  /// Writes the whole of summary.json (to its temporary, renamed by commit()).
  void write_summary(std::string_view json);
  bool failed() const noexcept;
  std::string error() const;
  /// Renames every temporary, or none. false: error(); nothing is left behind. `durable`
  /// (--durable): each file is fsync()ed before the renames and the folder after them.
  bool commit(bool durable = false);
  /// Removes the temporaries; returns the paths removed.
  std::vector<std::string> discard();

  const CsvFile& trajectories() const noexcept { return trajectories_; }
  const CsvFile& obstacles() const noexcept { return obstacles_; }
  const CsvFile& metrics() const noexcept { return metrics_; }
  const CsvFile& pairs() const noexcept { return pairs_; }
  const CsvFile& summary() const noexcept { return summary_; }
  std::size_t records() const noexcept { return records_; }
  const std::vector<std::string>& stale_removed() const noexcept { return stale_; }

 private:
  std::vector<CsvFile*> files() {
    return {&trajectories_, &obstacles_, &metrics_, &pairs_, &summary_};
  }
  std::vector<const CsvFile*> files() const {
    return {&trajectories_, &obstacles_, &metrics_, &pairs_, &summary_};
  }

  CsvFile trajectories_, obstacles_, metrics_, pairs_, summary_;
  std::string error_;
  std::string dir_;  ///< the folder of open()
  std::vector<std::string> stale_;
  PairsMode pairs_mode_ = PairsMode::all;
  std::size_t records_ = 0;
};

}  // namespace iapf::cli
