# usolver::network, the U-Solver network and the ResNet baseline in LibTorch (private to this
# target: nothing above it sees torch headers), model files, the trainer and the take solvers.
find_package(Torch CONFIG REQUIRED)
add_library(usolver_network
  src/unet.cpp src/model_io.cpp src/usolver_model.cpp src/trainer.cpp src/take_solver.cpp src/take_solvers.cpp
  src/training_flops.cpp src/fused_attention.cpp)
add_library(usolver::network ALIAS usolver_network)
target_include_directories(usolver_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_network
  PUBLIC usolver::inference usolver::fit usolver::motion usolver::core
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
# Torch's headers warn under -Wpedantic; they are not ours to fix.
target_compile_options(usolver_network PRIVATE -Wno-pedantic -Wno-unused-parameter)
