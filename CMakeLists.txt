cmake_minimum_required(VERSION 3.25)
project(usolver VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(USOLVER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(USOLVER_TRAINER_ONLY "Build only the solver libraries and usolver-train (LibTorch plus header-only dependencies; see docs/network.md)" OFF)
set(USOLVER_HEADER_DIR "" CACHE PATH "For USOLVER_TRAINER_ONLY: headers made by scripts/trainer_headers.sh")
option(USOLVER_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(USOLVER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(USOLVER_FUZZ "Build only the libFuzzer targets and what they parse with (clang; scripts/fuzz.sh)" OFF)

# Every executable lands in build/bin as usolver-<verb>.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wpedantic)
if(USOLVER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
include(cmake/instruction_set.cmake)
# The source tree's root, so tools and tests find the shipped profiles, models and demo capture.
set(USOLVER_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Binaries find the shipped models, profiles and demo capture in ../share/usolver beside their
# own folder (core/include/usolver/core/data_dir.hpp), in an install prefix and here alike: the
# build tree's share/usolver links to the source tree's folders.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/usolver)
foreach(pair "models;solver/models" "profiles;solver/profiles" "data;replay/data")
  list(GET pair 0 name)
  list(GET pair 1 source)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/usolver/${name})
    file(CREATE_LINK ${USOLVER_SOURCE_DIR}/${source} ${CMAKE_BINARY_DIR}/share/usolver/${name} SYMBOLIC)
  endif()
endforeach()

# Each folder is one layer (docs/architecture.md): core under everything; transport (wire format,
# sockets, receiver); solver (motion, fit, network, evaluation, report, pose solvers); replay;
# plugin (engine, C ABI, pipeline); tools (every usolver-<verb> main).
if(USOLVER_FUZZ)
  include(cmake/fuzz_only.cmake)
  return()
endif()
if(USOLVER_TRAINER_ONLY)
  include(cmake/trainer_only.cmake)
  add_subdirectory(core)
  add_subdirectory(solver)
  add_subdirectory(tools)
  return()
endif()

find_package(Threads REQUIRED)
find_package(FlatBuffers CONFIG REQUIRED)
find_package(cppzmq CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# moodycamel ships headers only, without a CMake config.
find_path(CONCURRENTQUEUE_INCLUDE_DIR concurrentqueue/blockingconcurrentqueue.h REQUIRED)
add_library(usolver_concurrentqueue INTERFACE)
target_include_directories(usolver_concurrentqueue SYSTEM INTERFACE ${CONCURRENTQUEUE_INCLUDE_DIR})
add_library(usolver::concurrentqueue ALIAS usolver_concurrentqueue)

add_subdirectory(core)
add_subdirectory(transport)
add_subdirectory(solver)
add_subdirectory(replay)
add_subdirectory(plugin)
add_subdirectory(tools)
add_subdirectory(examples)
if(USOLVER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(USOLVER_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)
