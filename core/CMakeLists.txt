# usolver::core, under everything: errors, exit codes, clocks, the CPU check, the data folder,
# marker-label matching, latency percentiles, the rate-limited log, signal handling and subject sharding. No ZeroMQ, flatbuffers or LibTorch.
add_library(usolver_core src/clock.cpp src/cpu_features.cpp src/data_dir.cpp src/latency_summary.cpp
  src/latency_histogram.cpp src/marker_label.cpp src/markup_escape.cpp src/host_port.cpp src/printable.cpp src/rate_limited_log.cpp src/shutdown.cpp src/subject_shard.cpp)
add_library(usolver::core ALIAS usolver_core)
target_include_directories(usolver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_core PUBLIC Threads::Threads ${CMAKE_DL_LIBS} PRIVATE spdlog::spdlog)
target_compile_definitions(usolver_core PUBLIC USOLVER_VERSION="${PROJECT_VERSION}")
# The CPU check runs before the rest can, so it is built for the baseline instruction set (the
# last -march on the command line wins).
set_source_files_properties(src/cpu_features.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")
