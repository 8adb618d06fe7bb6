# analyze: the estimators of the analysis library on simulate's run directories, and a
# generator of fake runs with known answers.
add_executable(analyze analyze.cpp)
target_link_libraries(analyze PRIVATE gfdr_analysis gfdr_run_io gfdr_program)
gfdr_plot_script(analyze ${CMAKE_CURRENT_SOURCE_DIR}/plot_analysis.py)

add_executable(make_fake_runs make_fake_runs.cpp)
target_link_libraries(make_fake_runs PRIVATE gfdr_run_io gfdr_program)

gfdr_add_gtest(analysis_analyze_cli_test SOURCES tests/analyze_cli_test.cpp
               LIBS gfdr_run_io LABELS unit)
target_compile_definitions(analysis_analyze_cli_test PRIVATE ANALYZE_EXECUTABLE="$<TARGET_FILE:analyze>")
add_dependencies(analysis_analyze_cli_test analyze)
