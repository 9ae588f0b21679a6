# Micro-benchmarks (Google Benchmark). Whole-scenario figures come from `rocklab bench`.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(WARNING "bench/ micro-benchmarks disabled: needs Google Benchmark (libbenchmark-dev)")
  return()
endif()
add_executable(rocklab_microbench engine_bench.cpp)
target_link_libraries(rocklab_microbench PRIVATE rocklab_engine benchmark::benchmark)

if(ROCKLAB_HAVE_GEOMETRY)
  add_executable(geometry_bench geometry_bench.cpp)
  target_link_libraries(geometry_bench PRIVATE rocklab_geometry benchmark::benchmark)
  target_compile_definitions(geometry_bench PRIVATE ROCKLAB_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/samples")
endif()
