// Library version. The top-level CMakeLists.txt parses the three IAPF_VERSION_* macros below to set
// project(iapf VERSION ...), so this header is the single source of truth: bump it here only.
#pragma once

#define IAPF_VERSION_MAJOR 0
#define IAPF_VERSION_MINOR 2
#define IAPF_VERSION_PATCH 0
#define IAPF_VERSION_STRING "0.2.0"

/// One comparable number, e.g. `#if IAPF_VERSION >= 100` for 0.1.0 or later.
#define IAPF_VERSION (IAPF_VERSION_MAJOR * 10000 + IAPF_VERSION_MINOR * 100 + IAPF_VERSION_PATCH)

namespace iapf {

struct Version {
  int major;
  int minor;
  int patch;
};

/// The version of the headers in use, for run-time reporting (e.g. `iapf_sim --version`).
inline constexpr Version kVersion{IAPF_VERSION_MAJOR, IAPF_VERSION_MINOR, IAPF_VERSION_PATCH};
inline constexpr const char* kVersionString = IAPF_VERSION_STRING;

}  // namespace iapf
