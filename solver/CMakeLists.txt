# Motion data and kinematics (Eigen and nlohmann-json only, so the trainer builds anywhere):
# skeletons, rotations, motion readers, marker layouts, data synthesis, metrics.
add_library(usolver_motion
  src/motion/rotation.cpp src/motion/skeleton.cpp src/motion/world_frame.cpp
  src/motion/asf_amc.cpp src/motion/bvh.cpp src/motion/take_comparison.cpp
  src/motion/skeleton_profile.cpp src/motion/marker_layout.cpp src/motion/layout_calibration.cpp
  src/motion/data_split.cpp src/motion/motion_library.cpp
  src/motion/corruption.cpp src/motion/subject_randomizer.cpp src/motion/window_generator.cpp
  src/motion/window_stream.cpp src/motion/metrics.cpp src/motion/paired_take.cpp src/motion/savitzky_golay.cpp)
add_library(usolver::motion ALIAS usolver_motion)
target_include_directories(usolver_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_motion
  PUBLIC Eigen3::Eigen usolver::errors Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(usolver_motion PUBLIC
  USOLVER_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")

# The classical kinematic fit (Eigen only): template body, per-frame Levenberg-Marquardt and the
# body calibration; the optimisation-based baseline usolver-solve and usolver-eval call "ik".
add_library(usolver_fit src/fit/kinematic_body.cpp src/fit/body_pose.cpp src/fit/kinematic_fit.cpp src/fit/body_calibration.cpp)
add_library(usolver::fit ALIAS usolver_fit)
target_include_directories(usolver_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_fit PUBLIC usolver::motion usolver::errors)
set_source_files_properties(src/fit/kinematic_fit.cpp PROPERTIES COMPILE_OPTIONS "-O3")

# The U-Solver network (LibTorch, private to this target: nothing above it sees torch headers).
find_package(Torch CONFIG REQUIRED)
add_library(usolver_network
  src/network/network_config.cpp src/network/safetensors.cpp src/network/unet.cpp
  src/network/model_metadata.cpp src/network/model_io.cpp src/network/streaming_model.cpp src/network/usolver_model.cpp src/network/trainer.cpp src/network/take_solver.cpp
  src/network/take_solvers.cpp)
add_library(usolver::network ALIAS usolver_network)
target_include_directories(usolver_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_network
  PUBLIC usolver::motion usolver::errors
  PRIVATE usolver::fit ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
# The streaming model's per-frame pass is the live hot path: small Eigen products, vectorised.
# -fopenmp-simd: the attention's `#pragma omp simd` reductions (no OpenMP runtime involved)
set_source_files_properties(src/network/streaming_model.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fopenmp-simd")
target_compile_definitions(usolver_network PRIVATE USOLVER_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models")
# Torch's headers warn under -Wpedantic; they are not ours to fix.
target_compile_options(usolver_network PRIVATE -Wno-pedantic -Wno-unused-parameter)

add_executable(usolver-train src/train_main.cpp)
target_link_libraries(usolver-train PRIVATE usolver::network usolver::transport nlohmann_json::nlohmann_json)
target_compile_definitions(usolver-train PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")

if(USOLVER_TRAINER_ONLY)
  return()
endif()

add_executable(usolver-data src/data_main.cpp)
target_link_libraries(usolver-data PRIVATE usolver::motion usolver::replay)
target_compile_definitions(usolver-data PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")

# The shipped default model (trained by usolver-train; see solver/models/README.md).
set(USOLVER_DEFAULT_MODEL "${CMAKE_CURRENT_SOURCE_DIR}/models/usolver-cmu41.safetensors")
set(USOLVER_STREAMING_MODEL "${CMAKE_CURRENT_SOURCE_DIR}/models/usolver-cmu41-stream.safetensors")

# Scoring against the test data (the synthetic test split, the real paired take).
add_library(usolver_evaluation src/network/evaluation.cpp)
add_library(usolver::evaluation ALIAS usolver_evaluation)
target_link_libraries(usolver_evaluation PUBLIC usolver::network PRIVATE usolver::replay)
add_executable(usolver-eval src/eval_main.cpp)
target_link_libraries(usolver-eval PRIVATE usolver::evaluation usolver::transport nlohmann_json::nlohmann_json)
target_compile_definitions(usolver-eval PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")
add_executable(usolver-compare src/compare_main.cpp)
target_link_libraries(usolver-compare PRIVATE usolver::evaluation usolver::transport nlohmann_json::nlohmann_json)
target_compile_definitions(usolver-compare PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")

# The solvers behind the PoseSolver interface: U-Solver and the classical cluster solver.
add_library(usolver_solver src/marker_profile.cpp src/cluster_solver.cpp src/network_solver.cpp)
add_library(usolver::solver ALIAS usolver_solver)
target_include_directories(usolver_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_solver
  PUBLIC usolver::transport
  PRIVATE usolver::network Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(usolver_solver PRIVATE
  USOLVER_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles" USOLVER_DEFAULT_MODEL="${USOLVER_DEFAULT_MODEL}"
  USOLVER_STREAMING_MODEL="${USOLVER_STREAMING_MODEL}")
add_executable(usolver-solve src/solve_main.cpp)
target_link_libraries(usolver-solve PRIVATE usolver::network usolver::replay)

# The HTML report of a solved take (no torch: it draws what it is given) and usolver-report.
add_library(usolver_report src/report/html_report.cpp)
add_library(usolver::report ALIAS usolver_report)
target_include_directories(usolver_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_report PUBLIC usolver::errors PRIVATE usolver::motion)
add_executable(usolver-report src/report_main.cpp)
target_link_libraries(usolver-report PRIVATE usolver::report usolver::network usolver::replay)
target_compile_definitions(usolver-report PRIVATE USOLVER_DEFAULT_MODEL="${USOLVER_DEFAULT_MODEL}"
  USOLVER_STREAMING_MODEL="${USOLVER_STREAMING_MODEL}")
