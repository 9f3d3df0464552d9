# Wire contract: flatbuffers schemas, codecs, ZeroMQ endpoints and the small shared utilities.

# The error types alone (header-only, no dependencies), for libraries below the transport.
add_library(usolver_errors INTERFACE)
target_include_directories(usolver_errors INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(usolver::errors ALIAS usolver_errors)

# The CPU check runs before the rest can, so it is built for the baseline instruction set (the
# last -march on the command line wins).
set_source_files_properties(src/cpu_features.cpp src/cpu_check_at_start.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")

if(USOLVER_TRAINER_ONLY)  # what usolver-train needs: the tool frame (CLI11, spdlog, signals)
  add_library(usolver_transport src/shutdown.cpp src/cpu_features.cpp src/cpu_check_at_start.cpp)
  add_library(usolver::transport ALIAS usolver_transport)
  target_include_directories(usolver_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(usolver_transport PUBLIC Threads::Threads spdlog::spdlog CLI11::CLI11)
  target_compile_definitions(usolver_transport PUBLIC USOLVER_VERSION="${PROJECT_VERSION}")
  return()
endif()

set(SCHEMAS common marker_frame skeleton_definition pose_frame status)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(GENERATED)
foreach(s ${SCHEMAS})
  list(APPEND GENERATED ${GEN_DIR}/${s}_generated.h)
endforeach()
set(SCHEMA_FILES)
foreach(s ${SCHEMAS})
  list(APPEND SCHEMA_FILES ${CMAKE_CURRENT_SOURCE_DIR}/schema/${s}.fbs)
endforeach()
add_custom_command(
  OUTPUT ${GENERATED}
  COMMAND flatbuffers::flatc --cpp --scoped-enums -o ${GEN_DIR} ${SCHEMA_FILES}
  DEPENDS ${SCHEMA_FILES}
  COMMENT "Generating flatbuffers headers")
add_custom_target(usolver_schemas DEPENDS ${GENERATED})

add_library(usolver_transport
  src/codec.cpp src/message_kind.cpp src/timecode.cpp src/skeleton_definition.cpp
  src/output_profile.cpp src/clock.cpp src/latency_summary.cpp src/latency_histogram.cpp src/shutdown.cpp src/rate_limited_log.cpp src/publisher.cpp src/subscriber.cpp
  src/cpu_features.cpp src/cpu_check_at_start.cpp)
add_library(usolver::transport ALIAS usolver_transport)
add_dependencies(usolver_transport usolver_schemas)
target_include_directories(usolver_transport
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${GEN_DIR})
target_link_libraries(usolver_transport
  PUBLIC Threads::Threads spdlog::spdlog cppzmq CLI11::CLI11
  PRIVATE flatbuffers::flatbuffers)
target_compile_definitions(usolver_transport PUBLIC USOLVER_VERSION="${PROJECT_VERSION}")


# usolver::receiver: the client library engines embed to receive solved skeletons.
add_library(usolver_receiver src/receiver.cpp)
add_library(usolver::receiver ALIAS usolver_receiver)
target_include_directories(usolver_receiver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_receiver PUBLIC usolver::transport PRIVATE cppzmq)
