# usolver::inference, running U-Solver without LibTorch: safetensors files, model metadata, the
# network config and the streaming model's per-frame pass in Eigen (what libusolver.so runs live).
add_library(usolver_inference src/network_config.cpp src/safetensors.cpp src/model_metadata.cpp src/streaming_model.cpp
  src/installed_layouts.cpp src/actor_input.cpp src/shipped_models.cpp)
add_library(usolver::inference ALIAS usolver_inference)
target_include_directories(usolver_inference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_inference PUBLIC usolver::core PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
# The streaming model's per-frame pass is the live hot path: small Eigen products, vectorised.
# -fopenmp-simd: the attention's `#pragma omp simd` reductions (no OpenMP runtime involved)
set_source_files_properties(src/streaming_model.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd")
