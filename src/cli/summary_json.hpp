// DIR/summary.json: the end-of-run summary as one JSON document (format: docs/metrics.md). Reads
// RunStatistics and FormationMetrics; computes no physics.
#pragma once

#include <iapf/sim/simulator.hpp>
#include <string>

#include "fcl_backend.hpp"

namespace iapf::cli {

/// `scenario_file`: the path as given on the command line.
std::string summary_json(const Sim& sim, const std::string& scenario_file);

}  // namespace iapf::cli
