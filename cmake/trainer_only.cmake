# USOLVER_TRAINER_ONLY: just the solver libraries and usolver-train, for a machine that has
# LibTorch (e.g. PyTorch's, with CUDA) and CMake but no package registry. The header-only
# dependencies come from the system when found, otherwise from USOLVER_HEADER_DIR, a folder made
# by scripts/trainer_headers.sh (eigen3/, nlohmann/, CLI/, spdlog/, fmt/).
find_package(Threads REQUIRED)
# Every target compiles with LibTorch's flags (notably _GLIBCXX_USE_CXX11_ABI, which PyTorch's
# builds may set to 0), so std::string and friends agree across the libraries.
find_package(Torch CONFIG REQUIRED)
string(APPEND CMAKE_CXX_FLAGS " ${TORCH_CXX_FLAGS}")

# An imported header-only target, unless the real package provides it.
function(usolver_headers target subdir)
  if(TARGET ${target})
    return()
  endif()
  if(NOT USOLVER_HEADER_DIR)
    message(FATAL_ERROR "${target} not found: run scripts/trainer_headers.sh DIR on a machine that has the "
                        "headers and configure with -DUSOLVER_HEADER_DIR=DIR")
  endif()
  add_library(${target} INTERFACE IMPORTED GLOBAL)
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${USOLVER_HEADER_DIR}/${subdir}")
endfunction()

find_package(Eigen3 3.4 CONFIG QUIET)
usolver_headers(Eigen3::Eigen eigen3)
find_package(nlohmann_json CONFIG QUIET)
usolver_headers(nlohmann_json::nlohmann_json "")
find_package(CLI11 CONFIG QUIET)
usolver_headers(CLI11::CLI11 "")
# spdlog and fmt header-only, so no compiled library has to match this machine's.
add_library(usolver_spdlog_headers INTERFACE)
if(USOLVER_HEADER_DIR)
  target_include_directories(usolver_spdlog_headers SYSTEM INTERFACE ${USOLVER_HEADER_DIR})
endif()
target_compile_definitions(usolver_spdlog_headers INTERFACE SPDLOG_HEADER_ONLY FMT_HEADER_ONLY SPDLOG_FMT_EXTERNAL)
add_library(spdlog::spdlog ALIAS usolver_spdlog_headers)
