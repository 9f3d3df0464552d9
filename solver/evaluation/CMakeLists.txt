# usolver::evaluation: scoring solvers against the test data (the synthetic test split, the real
# paired takes), for usolver-eval and usolver-compare.
add_library(usolver_evaluation src/evaluation.cpp)
add_library(usolver::evaluation ALIAS usolver_evaluation)
target_include_directories(usolver_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_evaluation PUBLIC usolver::network PRIVATE usolver::replay)
