// Problems found in a scenario, each tied to where its value came from, and the command-line
// overrides that can be such a source.
#pragma once

#include <string>

namespace iapf::cli {

/// Where a value came from: a line and column of the scenario file, or a command-line option.
struct SourceLocation {
  std::string source;  ///< the file name as given, or the option, e.g. "--set time.dt=0.1"
  int line = 0;        ///< 1-based; 0 when the source has no lines (a command-line option)
  int column = 0;      ///< 1-based
};

/// One problem. format() renders it as `FILE:LINE:COL: error: KEY.PATH: MESSAGE`, or
/// `OPTION: error: KEY.PATH: MESSAGE` for a value that came from the command line, on one line
/// (control characters escaped).
struct Diagnostic {
  SourceLocation where;
  std::string path;  ///< key path, e.g. "obstacles[2].radius"; empty for file-level problems
  std::string message;
};

std::string format(const Diagnostic& d);

/// A problem with a file as a whole (no line): it cannot be read, internal error.
Diagnostic file_problem(const std::string& file, std::string message);

/// A command-line change to one key of the YAML tree, applied before conversion. `value` is YAML
/// text ("10", ".inf", "[1, 2, 3]") when `parse_value`, else taken as one plain string scalar.
struct Override {
  std::string path;  ///< e.g. "controller.scales.length_unit", "uavs[0].position"
  std::string value;
  std::string origin;  ///< what the user typed, reported as the source: "--set time.dt=0.1"
  bool parse_value = true;
};

/// Parses `KEY.PATH=VALUE` (the argument of --set). Returns false and sets `error` when the text
/// is not of that form or the path is malformed (keys are [A-Za-z_][A-Za-z0-9_]*, indices [N]).
bool parse_override(const std::string& text, Override& out, std::string& error);

}  // namespace iapf::cli
