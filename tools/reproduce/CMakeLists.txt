# reproduce: the paper's figures from resumable ensembles on OpenMP threads and MPI ranks.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI COMPONENTS CXX)

add_executable(reproduce reproduce.cpp plan.cpp campaign.cpp figures.cpp figures_master.cpp
               figures_spectra.cpp figures_fdr.cpp fig11_results.cpp claims.cpp figure_json.cpp
               realization_file.cpp realization_kind.cpp staging.cpp
               run_ledger.cpp)
target_link_libraries(reproduce PRIVATE gfdr_measure gfdr_program OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
gfdr_plot_script(reproduce ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures.py)
if(MPI_CXX_FOUND)
  target_link_libraries(reproduce PRIVATE MPI::MPI_CXX)
  target_compile_definitions(reproduce PRIVATE GFDR_WITH_MPI)
endif()

find_program(GFDR_MPIRUN NAMES mpirun)
add_test(NAME reproduce_campaign_identity
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/campaign_identity_test.sh $<TARGET_FILE:reproduce>
          $<$<BOOL:${MPI_CXX_FOUND}>:${GFDR_MPIRUN}>)
set_tests_properties(reproduce_campaign_identity PROPERTIES LABELS reproduce TIMEOUT 900)
add_test(NAME reproduce_kept_results
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/kept_result_test.sh $<TARGET_FILE:reproduce>
          $<$<BOOL:${MPI_CXX_FOUND}>:${GFDR_MPIRUN}>)
set_tests_properties(reproduce_kept_results PROPERTIES LABELS reproduce TIMEOUT 900)
# The reductions and claims of the figures on a kept tiny campaign (golden_data/reproduce_tiny).
add_test(NAME reproduce_reductions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/reduction_test.sh $<TARGET_FILE:reproduce>
          ${PROJECT_SOURCE_DIR}/golden_data/reproduce_tiny)
set_tests_properties(reproduce_reductions PROPERTIES LABELS reproduce TIMEOUT 300)
# Unit tests in their own file: the sanitizer job builds every program named beside a unit test.
add_subdirectory(tests)
