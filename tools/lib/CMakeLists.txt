# The libraries under the programs: analysis (pure estimators), run_io (run directories and
# tables), measure (ensembles of the engine and the FDR measurements) and program (what every
# program shares). Included by prefix: "analysis/X.hpp", "run_io/X.hpp", "measure/X.hpp",
# "program/X.hpp" (docs/ARCHITECTURE.md).
add_subdirectory(program)
if(GFDR_ENGINE_ONLY)
  return()
endif()
add_subdirectory(analysis)
add_subdirectory(run_io)
add_subdirectory(measure)

# The shared plotting module and every verify case's picture (Python, beside the programs).
add_test(NAME plotting COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plotting/gfdr_plot_test.py)
set_tests_properties(plotting PROPERTIES LABELS unit)
