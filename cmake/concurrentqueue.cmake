# moodycamel's concurrentqueue ships headers only, without a CMake config: usolver::concurrentqueue.
find_path(CONCURRENTQUEUE_INCLUDE_DIR concurrentqueue/blockingconcurrentqueue.h REQUIRED)
add_library(usolver_concurrentqueue INTERFACE)
target_include_directories(usolver_concurrentqueue SYSTEM INTERFACE ${CONCURRENTQUEUE_INCLUDE_DIR})
add_library(usolver::concurrentqueue ALIAS usolver_concurrentqueue)
