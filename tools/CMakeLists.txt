add_executable(simulate simulate.cpp)
target_link_libraries(simulate PRIVATE gfdr_engine gfdr_program)

add_subdirectory(lib)
if(GFDR_ENGINE_ONLY)
  return()
endif()
add_subdirectory(analyze)

add_executable(golden-diff golden_diff.cpp)
target_link_libraries(golden-diff PRIVATE gfdr_program GSL::gsl tomlplusplus::tomlplusplus)
add_subdirectory(reproduce)

add_test(NAME golden_diff_behaviour
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/golden_diff_test.sh $<TARGET_FILE:golden-diff>)
set_tests_properties(golden_diff_behaviour PROPERTIES LABELS unit)

# House style: every C++ file as clang-format writes it; and the check fails on a file that is not.
add_test(NAME source_format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
add_test(NAME source_format_has_power COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_format_test.sh
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(source_format source_format_has_power PROPERTIES LABELS unit)

# clang-tidy over every source of this build with the checked-in .clang-tidy (any finding fails;
# label lint: it reads this build's compile_commands.json, so the release preset runs it), and
# the runner's own check that it reports a finding.
add_test(NAME clang_tidy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_clang_tidy.py --build ${CMAKE_BINARY_DIR})
set_tests_properties(clang_tidy PROPERTIES LABELS lint TIMEOUT 1500 COST 10000)
add_test(NAME clang_tidy_has_power COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/clang_tidy_test.sh)
set_tests_properties(clang_tidy_has_power PROPERTIES LABELS unit)

# Label programs, and the programs by path: the sanitizer job builds (in Debug with ASan) every
# $<TARGET_FILE> named in a file with unit tests, and verify and reproduce are not unit-tested.
add_test(NAME version_flag
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/version_flag_test.sh
          ${PROJECT_SOURCE_DIR}/reference_engine/scenes/r1_small.toml ${CMAKE_BINARY_DIR}/tools/simulate
          ${CMAKE_BINARY_DIR}/verification/verify ${CMAKE_BINARY_DIR}/tools/reproduce/reproduce
          ${CMAKE_BINARY_DIR}/tools/analyze/analyze ${CMAKE_BINARY_DIR}/tools/analyze/make_fake_runs
          ${CMAKE_BINARY_DIR}/tools/golden-diff ${CMAKE_BINARY_DIR}/benchmarks/make_stationary
          ${CMAKE_BINARY_DIR}/benchmarks/speed_accuracy)
set_tests_properties(version_flag PROPERTIES LABELS programs)

# The layers' include rules (docs/ARCHITECTURE.md), with a fake tree for each kind of violation.
add_test(NAME include_rules
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/include_rules_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(include_rules PROPERTIES LABELS unit)

# The engine-only build, configured and built from scratch without the test, benchmark and
# analysis dependencies (about a minute of compiling).
add_test(NAME engine_only_build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/engine_only_build_test.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/engine_only)
set_tests_properties(engine_only_build PROPERTIES LABELS programs TIMEOUT 600)
