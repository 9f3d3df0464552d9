# The solving side, one target per folder, each above the ones before it: motion (Eigen), fit
# (Eigen), inference (Eigen: the streaming model), network (LibTorch, private), then evaluation,
# report, pose_solvers (no LibTorch) and window_solver (LibTorch, a module loaded at run time).
add_subdirectory(motion)
add_subdirectory(fit)
add_subdirectory(inference)
add_subdirectory(network)
if(USOLVER_TRAINER_ONLY)
  return()
endif()
add_subdirectory(evaluation)
add_subdirectory(report)
add_subdirectory(pose_solvers)
add_subdirectory(window_solver)
