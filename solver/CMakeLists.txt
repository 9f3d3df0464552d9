# Motion data and kinematics (Eigen and nlohmann-json only, so the trainer builds anywhere):
# skeletons, rotations, motion readers, marker layouts, data synthesis, metrics.
add_library(usolver_motion
  src/motion/rotation.cpp src/motion/skeleton.cpp src/motion/world_frame.cpp
  src/motion/asf_amc.cpp src/motion/bvh.cpp src/motion/take_comparison.cpp
  src/motion/skeleton_profile.cpp src/motion/marker_layout.cpp src/motion/layout_calibration.cpp
  src/motion/data_split.cpp src/motion/motion_library.cpp
  src/motion/corruption.cpp src/motion/subject_randomizer.cpp src/motion/window_generator.cpp
  src/motion/window_stream.cpp src/motion/metrics.cpp)
add_library(usolver::motion ALIAS usolver_motion)
target_include_directories(usolver_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_motion
  PUBLIC Eigen3::Eigen usolver::errors Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(usolver_motion PUBLIC
  USOLVER_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")

# Marker profiles and the solvers behind the PoseSolver interface.
add_library(usolver_solver src/marker_profile.cpp src/cluster_solver.cpp)
add_library(usolver::solver ALIAS usolver_solver)
target_include_directories(usolver_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_solver
  PUBLIC usolver::transport
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(usolver_solver PRIVATE
  USOLVER_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")

add_executable(usolver-data src/data_main.cpp)
target_link_libraries(usolver-data PRIVATE usolver::motion usolver::replay)
target_compile_definitions(usolver-data PRIVATE USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")
