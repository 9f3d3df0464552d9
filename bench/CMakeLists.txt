# Measurements, not tests: each prints p50 / p99 / max.
add_executable(usolver-bench-pipeline pipeline_overhead.cpp)
target_link_libraries(usolver-bench-pipeline PRIVATE usolver::engine usolver::replay)
add_executable(usolver-bench-pacing pacing_jitter.cpp)
target_link_libraries(usolver-bench-pacing PRIVATE usolver::replay)
add_executable(usolver-bench-windows window_rate.cpp)
target_link_libraries(usolver-bench-windows PRIVATE usolver::motion)
target_compile_definitions(usolver-bench-windows PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")
find_package(benchmark CONFIG REQUIRED)
add_executable(usolver-bench-solver solver_speed.cpp)
target_link_libraries(usolver-bench-solver PRIVATE usolver::network usolver::solver usolver::replay usolver::capi
  benchmark::benchmark)
