# usolver::solver: the PoseSolver interface the live engine drives, and its solvers: U-Solver's
# streaming model (Eigen), the kinematic fit (ik), the classical marker-cluster solver, and the loader of window models
# from libusolver_window.so. No LibTorch: libusolver.so is built from this.
add_library(usolver_solver src/marker_profile.cpp src/cluster_solver.cpp src/network_solver.cpp src/kinematic_solver.cpp src/window_solver_module.cpp)
add_library(usolver::solver ALIAS usolver_solver)
target_include_directories(usolver_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_solver
  PUBLIC usolver::wire usolver::core usolver::inference usolver::motion usolver::fit
  PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
