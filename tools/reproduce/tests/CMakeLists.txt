gfdr_add_gtest(reproduce_unit_tests SOURCES dirty_tree_test.cpp staging_test.cpp ../staging.cpp
               LIBS gfdr_engine LABELS unit)
