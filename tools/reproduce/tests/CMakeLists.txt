gfdr_add_gtest(reproduce_unit_tests SOURCES dirty_tree_test.cpp LIBS gfdr_engine LABELS unit)
target_include_directories(reproduce_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
