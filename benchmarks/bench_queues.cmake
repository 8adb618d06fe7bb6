# Event-queue micro-benchmarks: hold model and a replay of the engine's queue operations.
add_executable(bench_queues ${CMAKE_CURRENT_LIST_DIR}/bench_queues.cpp)
target_link_libraries(bench_queues PRIVATE gfdr_engine benchmark::benchmark)
target_compile_definitions(bench_queues PRIVATE GFDR_SCENE_DIR="${PROJECT_SOURCE_DIR}/reference_engine/scenes")
