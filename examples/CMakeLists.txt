# Integration examples, built so they never rot.
add_executable(usolver-example-receiver engine_receiver.cpp)
target_link_libraries(usolver-example-receiver PRIVATE usolver::receiver)
