# Wire contract and its carriers: the flatbuffers format (wire), the ZeroMQ endpoints (sockets),
# the client library engines embed (receiver) and capture systems' own protocols (capture).
add_subdirectory(wire)
add_subdirectory(sockets)
add_subdirectory(receiver)
add_subdirectory(capture)
