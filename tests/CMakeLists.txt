find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that need ../shared skip with a message when it is absent.
set(USOLVER_SHARED_DIR "${USOLVER_SOURCE_DIR}/../shared" CACHE PATH "The shared data folder")

add_library(usolver_test_support INTERFACE)
target_include_directories(usolver_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(usolver_test_support INTERFACE
  USOLVER_SHARED_DIR="${USOLVER_SHARED_DIR}"
  USOLVER_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  USOLVER_SOURCE_DIR="${USOLVER_SOURCE_DIR}")
target_link_libraries(usolver_test_support INTERFACE GTest::gtest GTest::gtest_main)

# usolver_test(DIR/NAME [SERIAL] libs...): DIR/NAME.cpp, in the folder that mirrors its source's.
# SERIAL keeps other tests off the cores while it runs (end-to-end runs of the real-time tools,
# whose frame counts depend on getting the CPU).
function(usolver_test path)
  cmake_parse_arguments(T "SERIAL" "" "" ${ARGN})
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cpp)
  target_link_libraries(${name} PRIVATE usolver_test_support ${T_UNPARSED_ARGUMENTS})
  if(T_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# core/
usolver_test(core/test_cpu_features usolver::core usolver::tool_frame)
usolver_test(core/test_subject_shard usolver::core)
# The C ABI's host for an older CPU, which test_cpu_features runs under qemu-x86_64.
add_executable(c_api_on_old_cpu core/c_api_on_old_cpu.c)
set_source_files_properties(core/c_api_on_old_cpu.c PROPERTIES COMPILE_OPTIONS "-march=x86-64")
target_link_libraries(c_api_on_old_cpu PRIVATE usolver::capi)
add_dependencies(test_cpu_features c_api_on_old_cpu usolver-replay)
usolver_test(core/test_data_dir usolver::core)
usolver_test(core/test_printable usolver::core)
usolver_test(core/test_marker_label usolver::core)
usolver_test(core/test_markup_escape usolver::core)
usolver_test(core/test_host_port usolver::core)
usolver_test(core/test_latency_summary usolver::core)
usolver_test(core/test_latency_histogram usolver::core)

# transport/
usolver_test(transport/wire/test_codec usolver::wire)
usolver_test(transport/wire/test_message_kind usolver::wire)
usolver_test(transport/wire/test_timecode usolver::wire)
usolver_test(transport/wire/test_output_profile usolver::wire)
usolver_test(transport/sockets/test_publisher_subscriber usolver::transport)
usolver_test(transport/sockets/test_curve_keys usolver::transport)
usolver_test(transport/sockets/test_zap_authenticator usolver::transport)
usolver_test(transport/sockets/test_peer_limits usolver::transport)
usolver_test(transport/receiver/test_receiver usolver::receiver usolver::transport)
foreach(t natnet_message natnet_client qtm_client label_map packet_capture)
  usolver_test(transport/capture/test_${t} usolver::capture usolver::core)
endforeach()

# replay/
usolver_test(replay/test_c3d_reader usolver::replay)
usolver_test(replay/test_recording usolver::replay)
usolver_test(replay/test_pacer usolver::replay)
usolver_test(replay/test_c3d_writer usolver::replay)
usolver_test(replay/test_c3d_marker_frame usolver::replay)

# solver/
foreach(t rotation skeleton asf_amc bvh skeleton_profile marker_layout layout_model data_split motion_library corruption
          window_generator window_stream metrics savitzky_golay)
  usolver_test(solver/motion/test_${t} usolver::motion)
endforeach()
usolver_test(solver/motion/test_layout_calibration usolver::motion usolver::replay)
usolver_test(solver/fit/test_kinematic_fit usolver::fit)
usolver_test(solver/fit/test_body_calibration usolver::fit)
usolver_test(solver/fit/test_functional_joints usolver::fit)
usolver_test(solver/fit/test_rigid_pose usolver::fit)
usolver_test(solver/fit/test_guide_joints usolver::fit)
usolver_test(solver/fit/test_proportions usolver::fit)
usolver_test(solver/fit/test_actor usolver::fit)
usolver_test(solver/fit/test_actor_plausibility usolver::fit)
usolver_test(solver/inference/test_safetensors usolver::inference)
usolver_test(solver/inference/test_model_files usolver::inference nlohmann_json::nlohmann_json)
foreach(t trainer usolver_model streaming_model take_solvers actor_model)
  usolver_test(solver/network/test_${t} usolver::network)
endforeach()
usolver_test(solver/report/test_html_report usolver::report)
usolver_test(solver/pose_solvers/test_marker_profile usolver::solver)
usolver_test(solver/pose_solvers/test_cluster_solver usolver::solver)
usolver_test(solver/pose_solvers/test_network_solver usolver::solver usolver::network)
add_dependencies(test_network_solver usolver_window)

# plugin/
usolver_test(plugin/engine/test_marker_mapper usolver::engine)
usolver_test(plugin/engine/test_window_ring usolver::engine)
usolver_test(plugin/engine/test_solve_engine usolver::engine)
usolver_test(plugin/engine/test_rigid_output usolver::engine)
usolver_test(plugin/engine/test_online_calibration usolver::engine)
usolver_test(plugin/pipeline/test_pipeline usolver::plugin usolver::engine usolver::transport)
usolver_test(plugin/pipeline/test_plugin_engine usolver::plugin usolver::replay)
# The plugin's C ABI, from C: the header compiles as strict C99 and the library exports only
# its entry point.
add_executable(test_c_api plugin/capi/test_c_api.c)
set_target_properties(test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_c_api PRIVATE -Werror)
target_link_libraries(test_c_api PRIVATE usolver::capi m)
add_test(NAME CApi.DrivesTheEngineFromC COMMAND test_c_api ${CMAKE_CURRENT_BINARY_DIR}
  ${USOLVER_SOURCE_DIR}/solver/models/usolver-cmu41-stream.safetensors)
set_tests_properties(CApi.DrivesTheEngineFromC PROPERTIES TIMEOUT 120)
add_test(NAME CApi.ExportsOnlyTheEntryPoint
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin/capi/exports_only_entry_point.sh $<TARGET_FILE:usolver_capi>)

# tools/: the real executables end to end.
find_package(ZLIB REQUIRED)  # to read back the PNG Chromium renders of usolver-report's page
# scripts/train-gpu.sh dry-run on the CPU (issue 19); 77 = skipped without ../shared.
add_test(NAME TrainGpuScript.DryRunsOnTheCpu COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_train_gpu.sh ${USOLVER_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(TrainGpuScript.DryRunsOnTheCpu PROPERTIES RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77)
usolver_test(tools/test_tools SERIAL usolver::replay usolver::motion usolver::fit usolver::transport nlohmann_json::nlohmann_json ZLIB::ZLIB)
usolver_test(tools/test_capture_systems SERIAL usolver::replay nlohmann_json::nlohmann_json)
add_dependencies(test_tools usolver-live usolver-replay usolver-record usolver-listen usolver-data
  usolver-train usolver-eval usolver-solve usolver-calibrate usolver-report usolver-example-receiver)
add_dependencies(test_capture_systems usolver-live usolver-replay usolver-listen usolver-ingest)

# receivers/: the receivers people use, each against a real client nobody here wrote: import usolver
# (Debian's python3-zmq and python3-flatbuffers), liblo's oscdump and python3-liblo (usolver-vmc),
# Debian's blender headless (the add-on's record.py, and usolver-solve's BVH through Blender's
# importer), headless Chromium under playwright-core (usolver-view). A peer that is not installed
# makes its test skip (77); CI installs them all (.ci/run).
foreach(t python_receiver vmc blender view)
  add_test(NAME Receivers.${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/receivers/test_${t}.py)
  set_tests_properties(Receivers.${t} PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/receivers;USOLVER_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};USOLVER_SOURCE_DIR=${USOLVER_SOURCE_DIR};USOLVER_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()

# install/: the package as a user gets it (cmake --install to a prefix that is then moved; a C
# host and a CMake consumer against it; cpack -G DEB).
add_test(NAME Install.AMovedPrefixServesHostsConsumersAndTools
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR} ${USOLVER_SOURCE_DIR})
set_tests_properties(Install.AMovedPrefixServesHostsConsumersAndTools PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
