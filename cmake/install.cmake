# `cmake --install build --prefix P` and `cpack -G DEB`: the tools in P/bin; libusolver.so (the C
# ABI), libusolver_window.so (window models, LibTorch), libusolver_receiver.so and the
# libusolver_wire.so it links in P/lib; the
# headers in P/include; a CMake package (find_package(usolver): usolver::plugin, usolver::receiver)
# and usolver.pc; the models, profiles and demo capture in P/share/usolver, which the binaries find
# relative to themselves (core/include/usolver/core/data_dir.hpp), so P may be moved.
include(CMakePackageConfigHelpers)
set(usolver_tools)
foreach(t live replay record listen proxy keygen data train eval solve calibrate report compare ingest vmc view)
  list(APPEND usolver_tools usolver-${t})
endforeach()
set_target_properties(${usolver_tools} PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
set_target_properties(usolver_capi usolver_receiver usolver_wire_shared usolver_window PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS ${usolver_tools} RUNTIME DESTINATION bin)
install(TARGETS usolver_capi usolver_receiver usolver_wire_shared EXPORT usolverTargets LIBRARY DESTINATION lib)
install(TARGETS usolver_window LIBRARY DESTINATION lib)
install(FILES plugin/capi/include/usolver.h DESTINATION include)
install(DIRECTORY transport/receiver/include/ transport/wire/include/ DESTINATION include)
install(EXPORT usolverTargets NAMESPACE usolver:: DESTINATION lib/cmake/usolver)
configure_package_config_file(cmake/usolverConfig.cmake.in ${CMAKE_BINARY_DIR}/usolverConfig.cmake
  INSTALL_DESTINATION lib/cmake/usolver)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/usolverConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/usolverConfig.cmake ${CMAKE_BINARY_DIR}/usolverConfigVersion.cmake
  DESTINATION lib/cmake/usolver)
configure_file(cmake/usolver.pc.in ${CMAKE_BINARY_DIR}/usolver.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/usolver.pc DESTINATION lib/pkgconfig)
# The shipped models with their cards (not the training checkpoints), profiles, the demo capture
# with its attribution.
install(DIRECTORY solver/models/ DESTINATION share/usolver/models
  FILES_MATCHING PATTERN "*.safetensors" PATTERN "*.md" PATTERN "checkpoint*" EXCLUDE)
install(DIRECTORY solver/profiles/ DESTINATION share/usolver/profiles)
install(FILES replay/data/cmu_01_01.c3d replay/data/README.md DESTINATION share/usolver/data)

set(CPACK_PACKAGE_NAME usolver)
set(CPACK_PACKAGE_VENDOR "usolver")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Real-time motion-capture solver (U-Solver) with a ZeroMQ live pipeline")
set(CPACK_PACKAGE_CONTACT "usolver maintainers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
