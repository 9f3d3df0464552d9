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

# usolver_test(name [SERIAL] libs...): SERIAL keeps other tests off the cores while it runs
# (end-to-end runs of the real-time tools, whose frame counts depend on getting the CPU).
function(usolver_test name)
  cmake_parse_arguments(T "SERIAL" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE usolver_test_support ${T_UNPARSED_ARGUMENTS})
  if(T_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

usolver_test(test_codec usolver::transport)
usolver_test(test_cpu_features usolver::transport)
# The C ABI's host for an older CPU, which test_cpu_features runs under qemu-x86_64.
add_executable(c_api_on_old_cpu c_api_on_old_cpu.c)
set_source_files_properties(c_api_on_old_cpu.c PROPERTIES COMPILE_OPTIONS "-march=x86-64")
target_link_libraries(c_api_on_old_cpu PRIVATE usolver::capi)
add_dependencies(test_cpu_features c_api_on_old_cpu usolver-replay)
usolver_test(test_message_kind usolver::transport)
usolver_test(test_timecode usolver::transport)
usolver_test(test_latency_summary usolver::transport)
usolver_test(test_latency_histogram usolver::transport)
usolver_test(test_publisher_subscriber usolver::transport)
usolver_test(test_output_profile usolver::transport)
usolver_test(test_receiver usolver::receiver)
usolver_test(test_c3d_reader usolver::replay)
usolver_test(test_recording usolver::replay)
usolver_test(test_pacer usolver::replay)
usolver_test(test_c3d_writer usolver::replay)
usolver_test(test_c3d_marker_frame usolver::replay)
usolver_test(test_rotation usolver::motion)
usolver_test(test_skeleton usolver::motion)
usolver_test(test_asf_amc usolver::motion)
usolver_test(test_bvh usolver::motion)
usolver_test(test_skeleton_profile usolver::motion)
usolver_test(test_marker_layout usolver::motion)
usolver_test(test_layout_calibration usolver::motion usolver::replay)
usolver_test(test_data_split usolver::motion)
usolver_test(test_motion_library usolver::motion)
usolver_test(test_corruption usolver::motion)
usolver_test(test_window_generator usolver::motion)
usolver_test(test_window_stream usolver::motion)
usolver_test(test_metrics usolver::motion)
usolver_test(test_savitzky_golay usolver::motion)
usolver_test(test_kinematic_fit usolver::fit)
usolver_test(test_safetensors usolver::network)
usolver_test(test_trainer usolver::network)
usolver_test(test_usolver_model usolver::network)
usolver_test(test_streaming_model usolver::network)
usolver_test(test_take_solvers usolver::network)
usolver_test(test_html_report usolver::report)
usolver_test(test_marker_profile usolver::solver)
usolver_test(test_cluster_solver usolver::solver)
usolver_test(test_network_solver usolver::solver usolver::network)
usolver_test(test_marker_mapper usolver::engine)
usolver_test(test_window_ring usolver::engine)
usolver_test(test_solve_engine usolver::engine)
usolver_test(test_pipeline usolver::plugin usolver::engine)
usolver_test(test_plugin_engine usolver::plugin usolver::replay)
find_package(ZLIB REQUIRED)  # to read back the PNG Chromium renders of usolver-report's page
usolver_test(test_tools SERIAL usolver::replay usolver::motion nlohmann_json::nlohmann_json ZLIB::ZLIB)
# The end-to-end tests run the real executables.
add_dependencies(test_tools usolver-live usolver-replay usolver-record usolver-listen usolver-data
  usolver-train usolver-eval usolver-solve usolver-report usolver-example-receiver)

# The plugin's C ABI, from C: the header compiles as strict C99 and the library exports only
# its entry point.
add_executable(test_c_api test_c_api.c)
set_target_properties(test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_c_api PRIVATE -Werror)
target_link_libraries(test_c_api PRIVATE usolver::capi m)
add_test(NAME CApi.DrivesTheEngineFromC COMMAND test_c_api ${CMAKE_CURRENT_BINARY_DIR}
  ${USOLVER_SOURCE_DIR}/solver/models/usolver-cmu41-stream.safetensors)
set_tests_properties(CApi.DrivesTheEngineFromC PROPERTIES TIMEOUT 120)
add_test(NAME CApi.ExportsOnlyTheEntryPoint
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/exports_only_entry_point.sh $<TARGET_FILE:usolver_capi>)
