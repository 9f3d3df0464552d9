find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that need ../shared skip with a message when it is absent.
set(USOLVER_SHARED_DIR "${USOLVER_SOURCE_DIR}/../shared" CACHE PATH "The shared data folder")

add_library(usolver_test_support INTERFACE)
target_include_directories(usolver_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(usolver_test_support INTERFACE
  USOLVER_SHARED_DIR="${USOLVER_SHARED_DIR}"
  USOLVER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")
target_link_libraries(usolver_test_support INTERFACE GTest::gtest GTest::gtest_main)

function(usolver_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE usolver_test_support ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

usolver_test(test_codec usolver::transport)
usolver_test(test_message_kind usolver::transport)
usolver_test(test_timecode usolver::transport)
usolver_test(test_latency_summary usolver::transport)
usolver_test(test_publisher_subscriber usolver::transport)
usolver_test(test_c3d_reader usolver::replay)
usolver_test(test_recording usolver::replay)
usolver_test(test_pacer usolver::replay)
usolver_test(test_marker_profile usolver::solver)
usolver_test(test_cluster_solver usolver::solver)
usolver_test(test_marker_mapper usolver::plugin)
usolver_test(test_window_ring usolver::plugin)
usolver_test(test_pipeline usolver::plugin)
usolver_test(test_tools usolver::replay nlohmann_json::nlohmann_json)
# The end-to-end tests run the real executables.
add_dependencies(test_tools usolver-live usolver-replay usolver-record usolver-listen)
