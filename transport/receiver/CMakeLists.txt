# usolver::receiver, libusolver_receiver.so: the client library engines embed to receive solved
# skeletons (no CLI, no solver, no LibTorch; only ZeroMQ below it). Exports the Receiver class alone.
add_library(usolver_receiver SHARED src/receiver.cpp)
add_library(usolver::receiver ALIAS usolver_receiver)
set_target_properties(usolver_receiver PROPERTIES
  OUTPUT_NAME usolver_receiver EXPORT_NAME receiver VERSION ${PROJECT_VERSION} SOVERSION 0
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(usolver_receiver PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The message types it hands out, and their codecs, come from libusolver_wire.so (listed before
# the static transport, so the linker takes every wire symbol from it, none from usolver::wire).
target_link_libraries(usolver_receiver PUBLIC usolver::wire_shared PRIVATE usolver::transport cppzmq)
target_link_options(usolver_receiver PRIVATE "LINKER:--no-undefined")
