# usolver::motion, motion data and kinematics (Eigen and nlohmann-json only, so the trainer builds
# anywhere): skeletons, rotations, motion readers, marker layouts, data synthesis, metrics.
add_library(usolver_motion
  src/rotation.cpp src/skeleton.cpp src/world_frame.cpp src/asf_amc.cpp src/bvh.cpp src/take_comparison.cpp
  src/skeleton_profile.cpp src/marker_layout.cpp src/layout_model.cpp src/layout_calibration.cpp src/data_split.cpp
  src/motion_library.cpp src/corruption.cpp src/subject_randomizer.cpp src/window_generator.cpp
  src/window_stream.cpp src/metrics.cpp src/paired_take.cpp src/savitzky_golay.cpp src/skeleton_file.cpp src/marker_trajectories.cpp src/json_vec3.cpp)
add_library(usolver::motion ALIAS usolver_motion)
target_include_directories(usolver_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_motion
  PUBLIC Eigen3::Eigen usolver::core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
