# usolver::fit, the classical kinematic fit (Eigen only): template body, per-frame
# Levenberg-Marquardt and the body calibration; the baseline usolver-solve and usolver-eval call "ik".
add_library(usolver_fit src/actor.cpp src/actor_calibration.cpp src/actor_plausibility.cpp src/oracle_actor.cpp src/kinematic_body.cpp src/body_pose.cpp src/kinematic_fit.cpp src/rigid_pose.cpp src/body_calibration.cpp src/functional_joints.cpp src/take_calibration.cpp src/guide_joints.cpp src/proportions.cpp)
add_library(usolver::fit ALIAS usolver_fit)
target_include_directories(usolver_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_fit PUBLIC usolver::motion usolver::inference usolver::core PRIVATE nlohmann_json::nlohmann_json)
set_source_files_properties(src/kinematic_fit.cpp src/rigid_pose.cpp PROPERTIES COMPILE_OPTIONS "-O3")
