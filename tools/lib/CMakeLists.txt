# The libraries under the programs: analysis (pure estimators), run_io (run directories and
# tables) and measure (ensembles of the engine and the FDR measurements). Included by prefix:
# "analysis/X.hpp", "run_io/X.hpp", "measure/X.hpp" (docs/ARCHITECTURE.md).
add_subdirectory(analysis)
add_subdirectory(run_io)
if(NOT GFDR_ANALYSIS_ONLY)
  add_subdirectory(measure)
endif()
