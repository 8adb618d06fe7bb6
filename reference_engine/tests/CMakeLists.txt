gfdr_add_gtest(engine_unit_tests
  SOURCES atomic_file_test.cpp cell_grid_test.cpp neighbour_lists_test.cpp kernels_test.cpp
          engine_test.cpp scene_test.cpp
          simulation_test.cpp continuation_test.cpp
  LIBS gfdr_engine
  LABELS unit)
# The physics of the engine (label physics, also unit): event by event against the oracle, the
# long-run statistics of both, no overlap over ten million events, exact conservation and
# bookkeeping.
gfdr_add_gtest(engine_physics_tests SOURCES physics_test.cpp LIBS gfdr_engine LABELS unit physics)

# The simulate program on bad input: one clear line on stderr, exit code 2, nothing written.
add_test(NAME simulate_bad_input
  COMMAND ${CMAKE_COMMAND} -DSIMULATE=$<TARGET_FILE:simulate>
          -DCASES=${CMAKE_CURRENT_SOURCE_DIR}/bad_scenes -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_input
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.cmake)
set_tests_properties(simulate_bad_input PROPERTIES LABELS unit)
include(queue_tests.cmake)

add_test(NAME simulate_signal_restart
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_restart_test.sh $<TARGET_FILE:simulate>
          ${PROJECT_SOURCE_DIR}/reference_engine/scenes/paper_r1_g1e-2.toml ${CMAKE_CURRENT_BINARY_DIR}/signal_restart)
set_tests_properties(simulate_signal_restart PROPERTIES LABELS unit)

gfdr_add_gtest(engine_soak_tests SOURCES soak_test.cpp LIBS gfdr_engine LABELS soak)
target_compile_definitions(engine_soak_tests PRIVATE GFDR_SCENE_DIR="${PROJECT_SOURCE_DIR}/reference_engine/scenes")

add_test(NAME simulate_kill_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume_test.sh $<TARGET_FILE:simulate>
          ${PROJECT_SOURCE_DIR}/reference_engine/scenes/paper_r1_g1e-2.toml ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)
set_tests_properties(simulate_kill_resume PROPERTIES LABELS unit)

# Oracle.SameLongRunStatistics over 200 seeds: its false-failure rate measured (label calibration).
gfdr_add_gtest(long_run_calibration_test SOURCES long_run_calibration_test.cpp LIBS gfdr_engine
  LABELS calibration)
