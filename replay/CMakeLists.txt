# C3D reader, recording format, pacing, and the replay / record / listen tools.
add_library(usolver_replay src/c3d_reader.cpp src/c3d_writer.cpp src/recording.cpp src/pacer.cpp src/c3d_marker_frame.cpp)
add_library(usolver::replay ALIAS usolver_replay)
target_include_directories(usolver_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_replay PUBLIC usolver::transport)

foreach(tool replay record listen)
  add_executable(usolver-${tool} src/${tool}_main.cpp)
  target_link_libraries(usolver-${tool} PRIVATE usolver::replay nlohmann_json::nlohmann_json)
endforeach()
target_link_libraries(usolver-listen PRIVATE usolver::receiver)
target_compile_definitions(usolver_replay PUBLIC
  USOLVER_DEMO_CAPTURE="${CMAKE_CURRENT_SOURCE_DIR}/data/cmu_01_01.c3d")
