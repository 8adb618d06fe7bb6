add_executable(bench_events bench_events.cpp)
target_link_libraries(bench_events PRIVATE gfdr_engine benchmark::benchmark)
target_compile_definitions(bench_events PRIVATE GFDR_SCENE_DIR="${PROJECT_SOURCE_DIR}/reference_engine/scenes"
  GFDR_STATIONARY_DIR="${CMAKE_CURRENT_SOURCE_DIR}/stationary")

# Smoke runs: seconds, no timing assertion; but every named benchmark must have run and reported
# every counter (a filter that matches nothing passes on its own). Names and counters are
# comma-separated.
function(gfdr_bench_smoke name target benchmarks counters)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:${target}>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.json "-DBENCHMARKS=${benchmarks}"
            -DCOUNTERS=${counters} -DARGS=--benchmark_min_time=0.01,--benchmark_format=json
            -P ${PROJECT_SOURCE_DIR}/benchmarks/check_bench_smoke.cmake)
  set_tests_properties(${name} PROPERTIES LABELS bench)
endfunction()
set(event_counters events_per_second,collisions_per_second,ns_per_event,events_per_collision)
gfdr_bench_smoke(bench_events_smoke bench_events
  box_phi0.05/cell:1,box_phi0.05/cell:auto,paper_r0.99_g1e-3/cell:2,paper_r0.999_g1e-3/cell:auto,box_square_phi0.5/N:1000
  ${event_counters},cell_crossings_per_collision,partner_checks_per_event,bytes_per_disk)
# The neighbour-list engine's benchmarks, with its own counter (shell exits; no cell crossings).
gfdr_bench_smoke(bench_events_lists_smoke bench_events
  box_phi0.5/lists:0.4,paper_r0.99_g1e-3/lists:0.8
  ${event_counters},shell_exits_per_collision,partner_checks_per_event,bytes_per_disk)
include(bench_queues.cmake)

# The floor: the least work of one event's parts, all in L1 (docs/performance.md).
add_executable(bench_floor bench_floor.cpp)
target_link_libraries(bench_floor PRIVATE gfdr_engine benchmark::benchmark)
gfdr_bench_smoke(bench_floor_smoke bench_floor
  floor/partner_check,floor/cell_exits,floor/queue_hold,floor/collision ns_per_operation)

# Stationary starting states for bench_events (benchmarks/stationary/*.tsv, see README).
add_executable(make_stationary make_stationary.cpp)
target_link_libraries(make_stationary PRIVATE gfdr_engine gfdr_program)

# Speed against accuracy: verify's measurements on small columns, CPU time per error bar.
add_executable(speed_accuracy speed_accuracy.cpp)
target_link_libraries(speed_accuracy PRIVATE gfdr_measure gfdr_program nlohmann_json::nlohmann_json)
add_test(NAME speed_accuracy_smoke
  COMMAND speed_accuracy --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/speed_accuracy_smoke.json)
set_tests_properties(speed_accuracy_smoke PROPERTIES LABELS bench)

# results/TABLE.md is generated from results/bench_events.json, never copied.
add_test(NAME benchmarks_table COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/table_test.sh)
set_tests_properties(benchmarks_table PROPERTIES LABELS unit)
