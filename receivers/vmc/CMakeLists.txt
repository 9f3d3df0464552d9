# usolver::vmc: the VMC protocol (OSC over UDP) of usolver-vmc: OSC bundles and the mapping of
# usolver's skeleton onto Unity's HumanBodyBones.
add_library(usolver_vmc src/osc_bundle.cpp src/vmc_avatar.cpp)
add_library(usolver::vmc ALIAS usolver_vmc)
target_include_directories(usolver_vmc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_vmc PUBLIC usolver::wire PRIVATE usolver::core)
