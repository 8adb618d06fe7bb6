# analyze: simulate's run directories through the shared reducers of verify and reproduce
# (measure), and a generator of fake runs with known answers.
add_library(gfdr_analyze_core STATIC
  fdr_outputs.cpp
  outputs.cpp
  reduction.cpp
  response_outputs.cpp
  stationary_outputs.cpp)
target_include_directories(gfdr_analyze_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gfdr_analyze_core PUBLIC gfdr_run_io gfdr_measure gfdr_analysis gfdr_program)

add_executable(analyze analyze.cpp)
target_link_libraries(analyze PRIVATE gfdr_analyze_core)
gfdr_plot_script(analyze ${CMAKE_CURRENT_SOURCE_DIR}/plot_analysis.py)

add_executable(make_fake_runs make_fake_runs.cpp)
target_link_libraries(make_fake_runs PRIVATE gfdr_run_io gfdr_program)

gfdr_add_gtest(analysis_analyze_cli_test SOURCES tests/analyze_cli_test.cpp
               LIBS gfdr_run_io LABELS unit)
target_compile_definitions(analysis_analyze_cli_test PRIVATE ANALYZE_EXECUTABLE="$<TARGET_FILE:analyze>")
add_dependencies(analysis_analyze_cli_test analyze)

# analyze on engine realizations written as run directories gives reduce_fdr's numbers on the
# same realizations (~2 s).
gfdr_add_gtest(analyze_matches_reduce_fdr_test SOURCES tests/analyze_matches_reduce_fdr_test.cpp
               LIBS gfdr_analyze_core LABELS unit)
target_compile_definitions(analyze_matches_reduce_fdr_test
                           PRIVATE ANALYZE_EXECUTABLE="$<TARGET_FILE:analyze>")
add_dependencies(analyze_matches_reduce_fdr_test analyze)
