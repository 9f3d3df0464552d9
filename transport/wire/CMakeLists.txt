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

add_library(usolver_wire src/codec.cpp src/message_kind.cpp src/timecode.cpp src/skeleton_definition.cpp src/output_profile.cpp)
add_library(usolver::wire ALIAS usolver_wire)
add_dependencies(usolver_wire usolver_schemas)
target_include_directories(usolver_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${GEN_DIR})
target_link_libraries(usolver_wire PUBLIC usolver::core PRIVATE flatbuffers::flatbuffers)
