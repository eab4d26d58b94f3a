// YAML scenario file -> iapf::Scenario<double>, with every problem reported against the line and
// column it came from.
//
// load_scenario() parses the file, applies command-line overrides to the YAML tree (so they go
// through the same checks as the file), converts the tree key by key into the library's structs
// (unknown keys, wrong types and missing required keys are reported here, with a "did you mean"
// for near misses), then runs iapf::validate() and maps every ConfigIssue key path back to the
// YAML node it names (or, for a value that was never written, e.g. a default, to the nearest
// ancestor that was). Problems are collected, not thrown: a caller gets all of them at once.
//
// The schema is documented in scenarios/diamond.yaml; keys are named after the struct fields they
// fill (scenario.hpp, controller.hpp, fields/*.hpp). Pieces: diagnostic.hpp (the problem type and
// --set overrides), key_path.hpp, yaml_reader.hpp (typed reading with locations), this file's
// .cpp (the schema and the mapping of iapf::validate issues back to lines).
#pragma once

#include <iapf/sim/scenario.hpp>
#include <string>
#include <vector>

#include "diagnostic.hpp"

namespace iapf::cli {

struct LoadResult {
  Scenario<double> scenario;
  /// Every problem found, in file order where possible. Empty: `scenario` passed iapf::validate.
  std::vector<Diagnostic> errors;
};

/// Reads, overrides, converts and validates. Never throws; I/O and parser errors are diagnostics.
LoadResult load_scenario(const std::string& file, const std::vector<Override>& overrides);

}  // namespace iapf::cli
