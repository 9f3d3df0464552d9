# usolver::plugin: the live pipeline (ZeroMQ in and out around an Engine) and PluginEngine, the
# engine behind libusolver.so's C ABI that usolver-live runs on.
add_library(usolver_plugin src/pipeline.cpp src/plugin_engine.cpp)
add_library(usolver::plugin ALIAS usolver_plugin)
target_include_directories(usolver_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usolver_plugin
  PUBLIC usolver::engine_api usolver::core usolver::transport usolver::capture  # PipelineOptions carries SocketSecurity, a LabelMap
  PRIVATE usolver::capi spdlog::spdlog)
