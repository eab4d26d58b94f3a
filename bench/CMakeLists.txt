# Google Benchmark suite: one executable, iapf_bench. Built only with -DIAPF_BUILD_BENCH=ON;
# scripts/bench.sh configures build-bench/ (Release), builds and runs it (docs/performance.md).
find_package(benchmark REQUIRED)  # Debian: libbenchmark-dev

add_executable(iapf_bench
  bench_obstacles.cpp
  bench_controller.cpp
  bench_simulator.cpp)
target_link_libraries(iapf_bench PRIVATE iapf::iapf benchmark::benchmark benchmark::benchmark_main)
iapf_configure_own_target(iapf_bench)

# A smoke run inside ctest when the tests are built too: every benchmark once, very briefly
# (timings meaningless), except the N or M = 10000 rows whose set-up alone takes seconds. It
# proves the benchmarks still build and run; scripts/bench.sh does the real measurement.
if(IAPF_BUILD_TESTS)
  add_test(NAME bench.smoke
           COMMAND iapf_bench --benchmark_min_time=0.001 "--benchmark_filter=-(N:10000|M:10000)")
  set_tests_properties(bench.smoke PROPERTIES LABELS bench TIMEOUT 300)
endif()
