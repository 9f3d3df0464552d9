# usolver::report: the self-contained HTML page of a solved take (no torch: it draws what it is given).
add_library(usolver_report src/html_report.cpp)
add_library(usolver::report ALIAS usolver_report)
target_include_directories(usolver_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_report PUBLIC usolver::core PRIVATE usolver::motion)
