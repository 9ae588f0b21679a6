# Micro-benchmarks (Google Benchmark). Whole-scenario figures come from `rocklab bench`.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(WARNING "bench/ micro-benchmarks disabled: needs Google Benchmark (libbenchmark-dev)")
  return()
endif()
add_executable(rocklab_microbench engine_bench.cpp)
target_link_libraries(rocklab_microbench PRIVATE rocklab_engine benchmark::benchmark)
