# libusolver_window.so: window models behind the PoseSolver interface (LibTorch), loaded by
# usolver::solver only when a window model is asked for. Exports usolver_window_solver_create alone.
add_library(usolver_window MODULE src/window_solver.cpp)
set_target_properties(usolver_window PROPERTIES
  PREFIX "lib" OUTPUT_NAME usolver_window LIBRARY_OUTPUT_DIRECTORY ${CMAKE_LIBRARY_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(usolver_window PRIVATE usolver::solver usolver::network)
target_link_options(usolver_window PRIVATE "LINKER:--no-undefined")
