#include "recorder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <utility>

namespace iapf::cli {

bool Recorder::open(const std::string& dir, PairsMode pairs) {
  pairs_mode_ = pairs;
  dir_ = dir;
  const std::filesystem::path d(dir);
  const std::string traj = (d / "trajectories.csv").string();
  const std::string obst = (d / "obstacles.csv").string();
  const std::string metr = (d / "metrics.csv").string();
  const std::string pair = (d / "pairs.csv").string();
  const std::string summ = (d / "summary.json").string();
  // An earlier run's results stay until this run's are complete (commit()). A final name that
  // is a directory (or a FIFO, a device) would make that rename fail only at the very end, and
  // is nobody's result to replace: refuse it now.
  for (const std::string& final_path : {traj, obst, metr, pair, summ}) {
    struct stat st {};
    if (::lstat(final_path.c_str(), &st) != 0) continue;
    if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)) continue;  // a link is replaced, not followed
    error_ = final_path + " exists and is " +
             (S_ISDIR(st.st_mode) ? std::string("a directory") : std::string("not a regular file")) +
             "; not replacing it (remove it, or choose another --out)";
    return false;
  }
  stale_.clear();
  const std::pair<CsvFile*, const std::string*> order[] = {
      {&trajectories_, &traj}, {&obstacles_, &obst}, {&metrics_, &metr}, {&pairs_, &pair},
      {&summary_, &summ}};
  for (const auto& [file, path] : order) {
    const bool ok = file->open(*path);
    if (file->stale_removed()) stale_.push_back(file->temp_path());
    if (!ok) return false;
  }
  trajectories_.header(header(columns::trajectories));
  obstacles_.header(header(columns::obstacles));
  metrics_.header(header(columns::metrics));
  pairs_.header(header(columns::pairs));
  return true;
}

void Recorder::record(const Sim& sim) {
  trajectory_rows(sim, trajectories_);
  obstacle_rows(sim, records_ == 0, obstacles_);  // static obstacles on the first call only
  metrics_row(sim, metrics_);  // computed by the library (FormationMetrics), written here
  pair_rows(sim, pairs_mode_, pairs_);
  ++records_;
}

void Recorder::write_summary(std::string_view json) { summary_.text(json); }

bool Recorder::failed() const noexcept {
  for (const CsvFile* f : files())
    if (f->failed()) return true;
  return false;
}

std::string Recorder::error() const {
  if (!error_.empty()) return error_;
  for (const CsvFile* f : files())
    if (f->failed()) return f->error();
  return "";
}

bool Recorder::commit(bool durable) {
  if (failed()) {
    discard();
    return false;
  }
  // Every file is written out and closed before any is renamed: a failure or a signal while
  // writing (a full disk, SIGXFSZ) then leaves only temporaries, never a final file without the
  // others. trajectories.csv is renamed last: its presence means the run's output is complete.
  const std::vector<CsvFile*> order = {&summary_, &pairs_, &metrics_, &obstacles_, &trajectories_};
  for (CsvFile* f : order)
    if (!f->finish(durable)) {
      discard();  // the earlier results are untouched
      return false;
    }
  // Only now is the earlier result replaced. Its trajectories.csv goes first, so that while the
  // other files are being renamed (and if SIGKILL strikes then) the folder has no complete-
  // looking result: a mix of two runs is never marked complete.
  if (::unlink(trajectories_.final_path().c_str()) != 0 && errno != ENOENT) {
    error_ = "cannot remove the earlier " + trajectories_.final_path() + ": " +
             std::strerror(errno);
    discard();
    return false;
  }
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i]->publish()) continue;
    for (std::size_t k = 0; k < i; ++k) std::remove(order[k]->final_path().c_str());  // all or none
    discard();
    return false;
  }
  if (durable) {  // the renames themselves: the folder's entries
    const std::string dir = dir_.empty() ? std::string(".") : dir_;
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0 || (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS)) {
      error_ = "cannot sync the output directory " + dir + ": " + std::strerror(errno);
      if (fd >= 0) ::close(fd);
      return false;  // the files are in place, complete; only their durability is unproven
    }
    ::close(fd);
  }
  return true;
}

std::vector<std::string> Recorder::discard() {
  std::vector<std::string> removed;
  for (CsvFile* f : files()) {
    const std::string p = f->discard();
    if (!p.empty()) removed.push_back(p);
  }
  return removed;
}

}  // namespace iapf::cli
