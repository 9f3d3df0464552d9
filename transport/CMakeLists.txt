# Wire contract and its carriers: the flatbuffers format (wire), the ZeroMQ endpoints (sockets)
# and the client library engines embed (receiver).
add_subdirectory(wire)
add_subdirectory(sockets)
add_subdirectory(receiver)
