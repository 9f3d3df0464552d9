# A CMake project using the installed package, as an engine integration would.
cmake_minimum_required(VERSION 3.16)
project(usolver_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(usolver 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE usolver::plugin usolver::receiver)
