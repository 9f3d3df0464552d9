# usolver::transport: the ZeroMQ publisher and subscriber (each owned by one thread), CURVE keys and
# the ZAP authenticator that admits clients by key.
add_library(usolver_transport src/publisher.cpp src/subscriber.cpp src/curve_keys.cpp src/socket_security.cpp
  src/zap_authenticator.cpp src/connection_guard.cpp src/bind_endpoint.cpp)
add_library(usolver::transport ALIAS usolver_transport)
target_include_directories(usolver_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_transport PUBLIC usolver::wire cppzmq PRIVATE usolver::core spdlog::spdlog)
