// The end-of-run report on stdout and the --check verdict. Reads RunStatistics and
// FormationMetrics (which the simulator accumulates over every step, not only the recorded ones);
// computes no physics.
#pragma once

#include <cstdio>
#include <iapf/sim/simulator.hpp>
#include <string>
#include <vector>

#include "fcl_backend.hpp"

namespace iapf::cli {

struct RunReport {
  std::string scenario_file;
  double wall_seconds = 0;
  std::vector<std::string> outputs;  ///< "DIR/trajectories.csv (N rows)", ...
};

/// True when the run ended because time.duration was reached (else: every UAV arrived).
bool stopped_by_duration(const Sim& sim);

/// What --check requires: every UAV arrived (and is still there), min separation >=
/// safety.uav_separation, min obstacle clearance > 0, no NaN/Inf. Empty: passed.
std::vector<std::string> check_failures(const Sim& sim);

void print_summary(std::FILE* out, const Sim& sim, const RunReport& report,
                   bool check_requested);

}  // namespace iapf::cli
