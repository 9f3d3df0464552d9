# The Python package `usolver` in build/python: the wire's flatbuffers modules generated from the
# schemas (usolver/wire/), then the receiver's own sources. PYTHONPATH=build/python makes it
# importable from a checkout; `cmake --install` puts it in lib/python3/dist-packages.
set(PY_OUT ${CMAKE_BINARY_DIR}/python)
set(PY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/usolver/__init__.py ${CMAKE_CURRENT_SOURCE_DIR}/usolver/receiver.py)
set(PY_SCHEMAS)
foreach(s common marker_frame skeleton_definition pose_frame status)
  list(APPEND PY_SCHEMAS ${USOLVER_SOURCE_DIR}/transport/wire/schema/${s}.fbs)
endforeach()
add_custom_command(
  OUTPUT ${PY_OUT}/usolver/__init__.py ${PY_OUT}/usolver/receiver.py ${PY_OUT}/usolver/wire/PoseFrame.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${PY_OUT}/usolver
  COMMAND flatbuffers::flatc --python -o ${PY_OUT} ${PY_SCHEMAS}
  COMMAND ${CMAKE_COMMAND} -E copy ${PY_SOURCES} ${PY_OUT}/usolver/
  DEPENDS ${PY_SCHEMAS} ${PY_SOURCES}
  COMMENT "Generating the Python package usolver (build/python)")
add_custom_target(usolver_python ALL DEPENDS ${PY_OUT}/usolver/__init__.py)
install(DIRECTORY ${PY_OUT}/usolver DESTINATION lib/python3/dist-packages PATTERN __pycache__ EXCLUDE)
