# What every program shares (--version, exit codes, its own folder). Include as
# "program/program.hpp".
add_library(gfdr_program STATIC program.cpp)
target_include_directories(gfdr_program PUBLIC ${PROJECT_SOURCE_DIR}/tools/lib)
target_link_libraries(gfdr_program PUBLIC gfdr_engine CLI11::CLI11)

# Copies a program's plotting script and the shared plotting module beside its executable,
# where the program runs them (program::run_script); configure_file copies again when they
# change.
function(gfdr_plot_script target script)
  get_filename_component(name ${script} NAME)
  configure_file(${script} ${CMAKE_CURRENT_BINARY_DIR}/${name} COPYONLY)
  configure_file(${PROJECT_SOURCE_DIR}/tools/lib/plotting/gfdr_plot.py
                 ${CMAKE_CURRENT_BINARY_DIR}/gfdr_plot.py COPYONLY)
endfunction()

if(NOT GFDR_ENGINE_ONLY)
  gfdr_add_gtest(program_test SOURCES tests/program_test.cpp LIBS gfdr_program LABELS unit)
endif()
