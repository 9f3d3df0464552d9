# Every usolver-<verb> executable, on one frame (tool_main.hpp: --help / --version, logging,
# signals, exit codes, the start-up CPU check).
add_library(usolver_tool_frame STATIC src/cpu_check_at_start.cpp)
add_library(usolver::tool_frame ALIAS usolver_tool_frame)
target_include_directories(usolver_tool_frame PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_tool_frame PUBLIC usolver::core CLI11::CLI11 spdlog::spdlog)
# The CPU check runs before the rest can: built for the baseline instruction set.
set_source_files_properties(src/cpu_check_at_start.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")

# usolver_tool(NAME libs...): build/bin/usolver-NAME from src/NAME_main.cpp.
function(usolver_tool name)
  add_executable(usolver-${name} src/${name}_main.cpp)
  target_link_libraries(usolver-${name} PRIVATE usolver::tool_frame ${ARGN})
endfunction()

usolver_tool(train usolver::network nlohmann_json::nlohmann_json)
if(USOLVER_TRAINER_ONLY)
  return()
endif()
usolver_tool(data usolver::motion usolver::fit usolver::replay)
usolver_tool(eval usolver::evaluation nlohmann_json::nlohmann_json)
usolver_tool(compare usolver::evaluation nlohmann_json::nlohmann_json)
usolver_tool(solve usolver::network usolver::fit usolver::replay usolver::capture)
usolver_tool(calibrate usolver::fit usolver::inference usolver::replay)  # no LibTorch (the install test checks)
usolver_tool(report usolver::report usolver::network usolver::replay)
usolver_tool(replay usolver::replay usolver::transport usolver::capture nlohmann_json::nlohmann_json)
usolver_tool(ingest usolver::capture nlohmann_json::nlohmann_json)
usolver_tool(record usolver::replay usolver::transport nlohmann_json::nlohmann_json)
usolver_tool(listen usolver::receiver usolver::transport nlohmann_json::nlohmann_json)  # transport: key files
usolver_tool(vmc usolver::receiver usolver::vmc nlohmann_json::nlohmann_json)
# usolver-view: websocketpp and standalone asio (Debian's libwebsocketpp-dev, libasio-dev; header-only).
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)
usolver_tool(view usolver::receiver usolver::transport nlohmann_json::nlohmann_json)
target_include_directories(usolver-view SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(usolver-view PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
usolver_tool(live usolver::plugin nlohmann_json::nlohmann_json)
usolver_tool(proxy usolver::transport nlohmann_json::nlohmann_json)
usolver_tool(keygen usolver::transport)
