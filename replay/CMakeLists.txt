# usolver::replay: the C3D reader and writer, the recording format and real-time pacing.
add_library(usolver_replay src/c3d_reader.cpp src/c3d_writer.cpp src/recording.cpp src/pacer.cpp src/c3d_marker_frame.cpp
  src/demo_capture.cpp)
add_library(usolver::replay ALIAS usolver_replay)
target_include_directories(usolver_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_replay PUBLIC usolver::wire usolver::core)
