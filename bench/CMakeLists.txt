# Google Benchmark suite: one executable, iapf_bench. Built only with -DIAPF_BUILD_BENCH=ON;
# scripts/bench.sh configures build-bench/ (Release), builds and runs it (docs/performance.md).
find_package(benchmark REQUIRED)  # Debian: libbenchmark-dev

add_executable(iapf_bench
  bench_obstacles.cpp
  bench_controller.cpp
  bench_simulator.cpp)
target_link_libraries(iapf_bench PRIVATE iapf::iapf benchmark::benchmark benchmark::benchmark_main)
iapf_configure_own_target(iapf_bench)
