# The plugin: the solving engine, its C ABI (libusolver.so) and the live pipeline around it.
add_subdirectory(engine)
add_subdirectory(capi)
add_subdirectory(pipeline)
