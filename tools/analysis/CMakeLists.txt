# Analysis layer: pure estimators on arrays (gfdr_analysis), the run-directory reader
# and table writer (gfdr_analysis_io), the `analyze` program, and a fake-run generator.
# Works stand-alone (-DGFDR_ANALYSIS_ONLY=ON) and from tools/CMakeLists.txt.

add_library(gfdr_analysis STATIC
  src/fdr.cpp
  src/fourier_sum.cpp
  src/langevin_closed_form.cpp
  src/langevin_fit.cpp
  src/langevin_synthetic.cpp
  src/spectrum.cpp
  src/statistics.cpp
  src/step_response.cpp
  src/sum_rule.cpp
  src/two_bath_closed_form.cpp
  src/two_bath_synthetic.cpp
  src/velocity_distribution.cpp
  src/windowed_fdr.cpp
)
target_include_directories(gfdr_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# FFTW and GSL are implementation details: private, so users of the headers never see them.
target_link_libraries(gfdr_analysis PRIVATE PkgConfig::FFTW3 GSL::gsl Eigen3::Eigen)

# Reading and writing run directories and tables (not pure: kept out of gfdr_analysis).
add_library(gfdr_analysis_io STATIC
  io/fake_run_writer.cpp
  io/run_directory.cpp
  io/run_set.cpp
  io/staged_output.cpp
  io/tsv_table.cpp
)
target_include_directories(gfdr_analysis_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(gfdr_analysis_io PUBLIC gfdr_analysis nlohmann_json::nlohmann_json)

add_executable(analyze analyze.cpp)
target_link_libraries(analyze PRIVATE gfdr_analysis gfdr_analysis_io CLI11::CLI11)
target_compile_definitions(analyze PRIVATE
  GFDR_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_analysis.py")

add_executable(make_fake_runs make_fake_runs.cpp)
target_link_libraries(make_fake_runs PRIVATE gfdr_analysis_io CLI11::CLI11)

# Tests: label `unit`, fixed seeds, under a minute in total on 2 cores.
gfdr_add_gtest(analysis_closed_form_test SOURCES tests/closed_form_test.cpp
               LIBS gfdr_analysis GSL::gsl LABELS unit)
gfdr_add_gtest(analysis_synthetic_test SOURCES tests/synthetic_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_two_bath_test SOURCES tests/two_bath_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_fourier_test SOURCES tests/fourier_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_spectrum_test SOURCES tests/spectrum_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_step_response_test SOURCES tests/step_response_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_fdr_test SOURCES tests/fdr_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_sum_rule_test SOURCES tests/sum_rule_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_windowed_fdr_test SOURCES tests/windowed_fdr_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_langevin_fit_test SOURCES tests/langevin_fit_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_velocity_distribution_test SOURCES tests/velocity_distribution_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_scaling_test SOURCES tests/scaling_test.cpp
               LIBS gfdr_analysis LABELS unit)
gfdr_add_gtest(analysis_statistics_test SOURCES tests/statistics_test.cpp
               LIBS gfdr_analysis GSL::gsl LABELS unit)
gfdr_add_gtest(analysis_analyze_cli_test SOURCES tests/analyze_cli_test.cpp
               LIBS gfdr_analysis_io LABELS unit)
target_compile_definitions(analysis_analyze_cli_test PRIVATE ANALYZE_EXECUTABLE="$<TARGET_FILE:analyze>")
add_dependencies(analysis_analyze_cli_test analyze)
