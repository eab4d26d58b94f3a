# Google Benchmark suite: one executable, iapf_bench. Built only with -DIAPF_BUILD_BENCH=ON;
# scripts/bench.sh configures build-bench/ (Release), builds and runs it (docs/performance.md).
find_package(benchmark REQUIRED)  # Debian: libbenchmark-dev

# The benchmarks' optimisation flags when they are built only to be smoke-tested (scripts/test.sh
# passes its test programs' -O1): they compile in about half the time and still run in ctest.
# Measurements use build-bench/ (scripts/bench.sh, scripts/bench-swarm.sh), which leaves this
# empty: the build type's -O3.
set(IAPF_BENCH_OPT "" CACHE STRING
    "Optimisation flags of the benchmarks only, e.g. -O1 (empty: the build type's)")
function(iapf_configure_bench target)
  iapf_configure_own_target(${target})
  iapf_override_opt(${target} "${IAPF_BENCH_OPT}")
endfunction()

add_executable(iapf_bench
  bench_obstacles.cpp
  bench_controller.cpp
  bench_simulator.cpp)
target_link_libraries(iapf_bench PRIVATE iapf::iapf benchmark::benchmark benchmark::benchmark_main)
iapf_configure_bench(iapf_bench)

# The swarm benchmark (docs/performance.md, "Benchmarks that measure what users run"): a plain
# program, not Google Benchmark, because every repetition must build a fresh Simulator (Google
# Benchmark's repetitions re-run one benchmark function on state it keeps) and report the CPU time
# of all threads. scripts/bench-swarm.sh runs it, with RVO2-3D next to it when IAPF_RVO2_DIR is set.
add_executable(iapf_swarm_bench swarm_bench.cpp)
target_link_libraries(iapf_swarm_bench PRIVATE iapf::iapf)
iapf_configure_bench(iapf_swarm_bench)

# RVO2-3D for comparison (bench/rvo2/): only when IAPF_RVO2_DIR points at its source tree. Never
# needed by the tests (CI has no network to fetch it).
set(IAPF_RVO2_DIR "" CACHE PATH
    "RVO2-3D source tree (github.com/snape/RVO2-3D) to build bench/rvo2 against; empty: none")
if(IAPF_RVO2_DIR)
  add_subdirectory(rvo2)
endif()

# A smoke run inside ctest when the tests are built too: every benchmark once, very briefly
# (timings meaningless), except the N or M = 10000 rows whose set-up alone takes seconds, then the
# swarm benchmark once at N = M = 50. It proves the benchmarks still build and run;
# scripts/bench.sh and scripts/bench-swarm.sh do the real measurement.
# libbenchmark exits 0 on SkipWithError and on a filter that matches nothing: smoke.cmake fails
# the test then (it reads the JSON report).
if(IAPF_BUILD_TESTS)
  add_test(NAME bench.smoke
           COMMAND "${CMAKE_COMMAND}" "-DBENCH=$<TARGET_FILE:iapf_bench>"
                   "-DSWARM=$<TARGET_FILE:iapf_swarm_bench>"
                   "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake" --
                   --benchmark_min_time=0.001 "--benchmark_filter=-(N:10000|M:10000)")
  set_tests_properties(bench.smoke PROPERTIES LABELS bench TIMEOUT 300)
  # Float: the grids and candidate lists fly the swarm the all-pairs scan flies (same end state).
  add_test(NAME bench.swarm_float_lists
           COMMAND "${CMAKE_COMMAND}" "-DSWARM=$<TARGET_FILE:iapf_swarm_bench>"
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/same_end_state.cmake")
  set_tests_properties(bench.swarm_float_lists PROPERTIES LABELS bench TIMEOUT 300)
endif()
