# Reading and writing simulate's run directories and tables (not pure: kept out of the analysis
# library), and a checked run set as the measurement layer's realizations. Include as
# "run_io/X.hpp".
add_library(gfdr_run_io STATIC
  fake_run_writer.cpp
  realization_adapter.cpp
  run_directory.cpp
  run_set.cpp
  staged_output.cpp
  tsv_table.cpp
)
target_include_directories(gfdr_run_io PUBLIC ${PROJECT_SOURCE_DIR}/tools/lib)
target_link_libraries(gfdr_run_io PUBLIC gfdr_measure gfdr_analysis gfdr_engine
                      nlohmann_json::nlohmann_json)
