# RVO2-3D for the swarm comparison (scripts/bench-swarm.sh, docs/performance.md): only when
# IAPF_RVO2_DIR names its source tree (github.com/snape/RVO2-3D, Apache-2.0; fetched by whoever
# runs the comparison, never by the tests, never copied into this repository).
#
# Its own CMakeLists.txt requires CMake >= 3.26 and Debian 12 ships 3.25, so its library is
# compiled here from its unmodified sources (src/*.cc of IAPF_RVO2_DIR) with the settings its
# CMakeLists.txt applies to a Release build: C++98, -O3 -DNDEBUG (the build type's flags, as for
# ours), a shared library with hidden visibility (BUILD_SHARED_LIBS is ON when it is the top-level
# project), position-independent code, its ENABLE_HARDENING defaults (ON: _FORTIFY_SOURCE=2,
# -fcf-protection, -fno-common, -fstack-clash-protection, -fstack-protector-strong and the -z
# link options, each where the toolchain accepts it, as its checks do) and -Wall
# -Wformat-security. Two builds:
#   rvo3d_default  its default options, except ENABLE_OPENMP=ON (its default is OFF; RVO2-3D's
#                  doStep is an OpenMP loop, and the comparison runs it on as many threads as
#                  iapf: OMP_NUM_THREADS)
#   rvo3d_lto      the same with its ENABLE_INTERPROCEDURAL_OPTIMIZATION=ON (CMake's IPO: -flto
#                  for GCC); it matters for RVO2-3D because its Vector3 operators are out-of-line
#                  functions in Vector3.cc
# and a driver for each, rvo2_swarm_default and rvo2_swarm_lto (the same rvo2_swarm.cpp).
if(NOT EXISTS "${IAPF_RVO2_DIR}/src/RVOSimulator.cc" OR NOT EXISTS "${IAPF_RVO2_DIR}/src/RVO.h")
  message(FATAL_ERROR "IAPF_RVO2_DIR=${IAPF_RVO2_DIR} is not an RVO2-3D source tree "
                      "(no src/RVOSimulator.cc, src/RVO.h)")
endif()
if(CMAKE_VERSION VERSION_LESS 3.18)
  message(FATAL_ERROR "bench/rvo2 needs CMake >= 3.18 (check_linker_flag)")
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)
include(CheckCXXCompilerFlag)
include(CheckLinkerFlag)
include(CheckIPOSupported)
include(GenerateExportHeader)

set(_rvo_src "${IAPF_RVO2_DIR}/src")
set(_rvo_sources "${_rvo_src}/Agent.cc" "${_rvo_src}/KdTree.cc" "${_rvo_src}/Plane.cc"
                 "${_rvo_src}/RVOSimulator.cc" "${_rvo_src}/Vector3.cc")

# Its hardening and warning flags, kept only where the compiler or linker accepts them (as its own
# check_cxx_compiler_flag / check_linker_flag calls do).
set(_rvo_compile_options)
foreach(_flag -Wall -Wformat-security -Werror=format-security -D_FORTIFY_SOURCE=2
              -fcf-protection -fno-common -fstack-clash-protection -fstack-protector-strong)
  string(MAKE_C_IDENTIFIER "IAPF_RVO2_CXX${_flag}" _var)
  check_cxx_compiler_flag("${_flag}" ${_var})
  if(${_var})
    list(APPEND _rvo_compile_options "${_flag}")
  endif()
endforeach()
set(_rvo_link_options)
foreach(_flag -Wl,-Bsymbolic-functions -Wl,-z,defs -Wl,-z,noexecstack -Wl,-z,now -Wl,-z,relro
              -Wl,-z,separate-code -Wl,--as-needed)
  string(MAKE_C_IDENTIFIER "IAPF_RVO2_LD${_flag}" _var)
  check_linker_flag(CXX "${_flag}" ${_var})
  if(${_var})
    list(APPEND _rvo_link_options "${_flag}")
  endif()
endforeach()
check_ipo_supported(RESULT _rvo_ipo OUTPUT _rvo_ipo_output LANGUAGES CXX)
if(NOT _rvo_ipo)
  message(FATAL_ERROR "bench/rvo2: interprocedural optimisation (LTO) is not supported by this "
                      "toolchain, so RVO2-3D's LTO build cannot be made: ${_rvo_ipo_output}")
endif()

function(iapf_rvo2_library target ipo)
  add_library(${target} SHARED ${_rvo_sources})
  # Its Export.h (RVO3D_EXPORT), generated as its src/CMakeLists.txt generates it; one per build.
  generate_export_header(${target} BASE_NAME RVO3D
                         EXPORT_FILE_NAME "${CMAKE_CURRENT_BINARY_DIR}/${target}/Export.h")
  target_include_directories(${target} SYSTEM PUBLIC "${_rvo_src}"
                                                     "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  set_target_properties(${target} PROPERTIES
    CXX_STANDARD 98 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    INTERPROCEDURAL_OPTIMIZATION ${ipo})
  target_compile_options(${target} PRIVATE ${_rvo_compile_options})
  target_link_options(${target} PRIVATE ${_rvo_link_options})
  target_link_libraries(${target} PRIVATE OpenMP::OpenMP_CXX)
endfunction()

iapf_rvo2_library(rvo3d_default OFF)
iapf_rvo2_library(rvo3d_lto ON)

foreach(_variant default lto)
  add_executable(rvo2_swarm_${_variant} rvo2_swarm.cpp)
  target_link_libraries(rvo2_swarm_${_variant} PRIVATE rvo3d_${_variant} OpenMP::OpenMP_CXX)
  set_target_properties(rvo2_swarm_${_variant} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  iapf_configure_own_target(rvo2_swarm_${_variant})
endforeach()

# The commit of the tree, for the report (scripts/bench-swarm.sh prints it): git, or a file
# COMMIT at its root (e.g. written next to a `git archive` export).
# (Only when IAPF_RVO2_DIR is itself the top of a git work tree: a folder inside another
# repository must not report that repository's commit.)
set(_rvo_commit unknown)
execute_process(COMMAND git -C "${IAPF_RVO2_DIR}" rev-parse --show-toplevel HEAD
                OUTPUT_VARIABLE _rvo_git_out OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _rvo_git ERROR_QUIET)
get_filename_component(_rvo_real "${IAPF_RVO2_DIR}" REALPATH)
if(_rvo_git EQUAL 0)
  string(REPLACE "\n" ";" _rvo_git_out "${_rvo_git_out}")
  list(GET _rvo_git_out 0 _rvo_top)
  get_filename_component(_rvo_top "${_rvo_top}" REALPATH)
  if(_rvo_top STREQUAL _rvo_real)
    list(GET _rvo_git_out 1 _rvo_commit)
  endif()
endif()
if(_rvo_commit STREQUAL "unknown" AND EXISTS "${IAPF_RVO2_DIR}/COMMIT")
  file(STRINGS "${IAPF_RVO2_DIR}/COMMIT" _rvo_commit LIMIT_COUNT 1)
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/rvo2_commit.txt" "${_rvo_commit}\n")
message(STATUS "iapf: RVO2-3D from ${IAPF_RVO2_DIR} (commit ${_rvo_commit}), default and LTO builds")
