# usolver::capture: capture systems' own protocols in and out. NatNet (OptiTrack Motive) and QTM RT
# (Qualisys) decoders, encoders, clients (usolver-live --in natnet:// | qtm://) and servers
# (usolver-replay --serve), packet captures, and --labels maps. POSIX sockets; no ZeroMQ.
add_library(usolver_capture src/natnet_message.cpp src/natnet_subjects.cpp src/natnet_client.cpp src/natnet_server.cpp
  src/qtm_packet.cpp src/qtm_client.cpp src/qtm_server.cpp src/capture_source.cpp src/capture_url.cpp src/packet_capture.cpp
  src/label_map.cpp src/socket_fd.cpp)
add_library(usolver::capture ALIAS usolver_capture)
target_include_directories(usolver_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_capture PUBLIC usolver::wire PRIVATE usolver::core spdlog::spdlog nlohmann_json::nlohmann_json)
