add_executable(simulate simulate.cpp)
target_link_libraries(simulate PRIVATE gfdr_engine CLI11::CLI11)

add_subdirectory(analysis)

add_executable(golden-diff golden_diff.cpp)
target_link_libraries(golden-diff PRIVATE CLI11::CLI11)
add_subdirectory(reproduce)

add_test(NAME golden_diff_behaviour
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/golden_diff_test.sh $<TARGET_FILE:golden-diff>)
set_tests_properties(golden_diff_behaviour PROPERTIES LABELS unit)
