# bench.smoke's driver: runs iapf_bench once and fails when the run proves nothing.
#
#   cmake -DBENCH=path/to/iapf_bench -DOUT=result.json [-DMIN_COUNT=N]
#         [-DSWARM=path/to/iapf_swarm_bench] -P smoke.cmake -- ARGS...
#
# libbenchmark (1.7.1, Debian 12) exits 0 when a benchmark calls SkipWithError (our set-up checks
# do, e.g. "set-up: barrier hit") and when --benchmark_filter matches nothing, so its exit status
# alone cannot fail the smoke test. This script also writes the JSON report (--benchmark_out) and
# fails unless the program exited 0, at least MIN_COUNT (default 1) benchmarks ran, and none of
# them reported an error; every errored benchmark is listed by name with its message. The console
# output stays on stdout, for ctest's log. Plain CMake 3.16 (no string(JSON)): the reporter writes
# one key per line, which the regular expressions below rely on.
#
# With -DSWARM, it then runs the swarm benchmark once at a tiny size (N = 50, M = 50, 1 repetition
# of 2 steps, metrics on, 2 threads) and fails on a non-zero exit or when its output lacks the
# world, repetition and summary lines: iapf_swarm_bench is a plain program (not Google Benchmark),
# so its exit status is meaningful (it fails itself on a non-finite state or repetitions that
# disagree).
cmake_minimum_required(VERSION 3.16)

if(NOT BENCH OR NOT OUT)
  message(FATAL_ERROR "usage: cmake -DBENCH=EXE -DOUT=FILE.json [-DMIN_COUNT=N] -P smoke.cmake -- ARGS")
endif()
if(NOT DEFINED MIN_COUNT)
  set(MIN_COUNT 1)
endif()

# The arguments after "--" go to the benchmark.
set(_args)
set(_after_dashes FALSE)
foreach(_i RANGE ${CMAKE_ARGC})
  if(_i EQUAL CMAKE_ARGC)
    break()
  endif()
  if(_after_dashes)
    list(APPEND _args "${CMAKE_ARGV${_i}}")
  elseif("${CMAKE_ARGV${_i}}" STREQUAL "--")
    set(_after_dashes TRUE)
  endif()
endforeach()

file(REMOVE "${OUT}")
execute_process(COMMAND "${BENCH}" ${_args} "--benchmark_out=${OUT}" --benchmark_out_format=json
                RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "bench.smoke: ${BENCH} exited with ${_rc}")
endif()
if(NOT EXISTS "${OUT}")
  message(FATAL_ERROR "bench.smoke: ${BENCH} wrote no JSON report to ${OUT}")
endif()
file(READ "${OUT}" _json)

# Each benchmark run is an object in "benchmarks" whose first key is "name" (the context's keys
# are host_name, executable, ...: none is exactly "name").
string(REGEX MATCHALL "\n[ \t]*\"name\": \"[^\"\n]*\"" _names "${_json}")
list(LENGTH _names _count)

# An errored run has "error_occurred": true and "error_message"; split the report into objects
# (no benchmark object nests another) and report each errored one by name.
set(_errors)
string(REGEX MATCHALL "{[^{}]*}" _objects "${_json}")
foreach(_o IN LISTS _objects)
  if(_o MATCHES "\"error_occurred\": true")
    string(REGEX MATCH "\"name\": \"([^\"\n]*)\"" _ "${_o}")
    set(_name "${CMAKE_MATCH_1}")
    string(REGEX MATCH "\"error_message\": \"([^\n]*)\"" _ "${_o}")
    list(APPEND _errors "${_name}: ${CMAKE_MATCH_1}")
  endif()
endforeach()
list(LENGTH _errors _error_count)

if(_error_count GREATER 0)
  string(REPLACE ";" "\n  " _list "${_errors}")
  message(FATAL_ERROR "bench.smoke: ${_error_count} of ${_count} benchmarks reported an error "
                      "(SkipWithError; libbenchmark still exits 0):\n  ${_list}")
endif()
if(_count LESS MIN_COUNT)
  message(FATAL_ERROR "bench.smoke: ${_count} benchmarks ran, expected at least ${MIN_COUNT} "
                      "(does --benchmark_filter match nothing? libbenchmark still exits 0)")
endif()
message(STATUS "bench.smoke: ${_count} benchmarks ran, none reported an error")

if(SWARM)
  execute_process(COMMAND "${SWARM}" --n 50 --m 50 --reps 1 --steps 2 --threads 2 --metrics on
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  message("${_out}${_err}")
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "bench.smoke: ${SWARM} exited with ${_rc}")
  endif()
  foreach(_kind world rep summary)
    if(NOT _out MATCHES "\"kind\": \"${_kind}\"")
      message(FATAL_ERROR "bench.smoke: ${SWARM} printed no \"${_kind}\" line")
    endif()
  endforeach()
  message(STATUS "bench.smoke: iapf_swarm_bench ran (N = 50, M = 50, 1 repetition)")
endif()
