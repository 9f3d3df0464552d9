# usolver::wire: the message types, their flatbuffers schemas and codecs, topics, timecode and the
# output profiles. No sockets.
set(SCHEMAS common marker_frame skeleton_definition pose_frame status)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(GENERATED)
set(SCHEMA_FILES)
foreach(s ${SCHEMAS})
  list(APPEND GENERATED ${GEN_DIR}/${s}_generated.h)
  list(APPEND SCHEMA_FILES ${CMAKE_CURRENT_SOURCE_DIR}/schema/${s}.fbs)
endforeach()
add_custom_command(
  OUTPUT ${GENERATED}
  COMMAND flatbuffers::flatc --cpp --scoped-enums -o ${GEN_DIR} ${SCHEMA_FILES}
  DEPENDS ${SCHEMA_FILES}
  COMMENT "Generating flatbuffers headers")
add_custom_target(usolver_schemas DEPENDS ${GENERATED})

# Compiled once: a static library for the tools and libusolver.so (which stands alone), and
# libusolver_wire.so for libusolver_receiver.so, so an engine embedding the receiver has one copy.
add_library(usolver_wire_objects OBJECT src/codec.cpp src/message_kind.cpp src/timecode.cpp src/skeleton_definition.cpp src/output_profile.cpp)
add_dependencies(usolver_wire_objects usolver_schemas)
target_include_directories(usolver_wire_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${GEN_DIR})
target_link_libraries(usolver_wire_objects PUBLIC usolver::core PRIVATE flatbuffers::flatbuffers)

add_library(usolver_wire STATIC $<TARGET_OBJECTS:usolver_wire_objects>)
add_library(usolver::wire ALIAS usolver_wire)
target_include_directories(usolver_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_wire PUBLIC usolver::core PRIVATE flatbuffers::flatbuffers)

if(USOLVER_FUZZ)  # the fuzz build links no shared library (clang leaves ASan's runtime to executables)
  return()
endif()
add_library(usolver_wire_shared SHARED $<TARGET_OBJECTS:usolver_wire_objects>)
add_library(usolver::wire_shared ALIAS usolver_wire_shared)
set_target_properties(usolver_wire_shared PROPERTIES OUTPUT_NAME usolver_wire EXPORT_NAME wire VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(usolver_wire_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(usolver_wire_shared PRIVATE usolver::core flatbuffers::flatbuffers)
target_link_options(usolver_wire_shared PRIVATE "LINKER:--no-undefined")
