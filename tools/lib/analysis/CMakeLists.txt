# The analysis library: pure estimators on arrays (spectra, step responses, FDR comparisons,
# statistics, closed forms and synthetic data of known answers). It depends on no other layer;
# FFTW and GSL are private, so users of the headers never see them. Include as "analysis/X.hpp".
add_library(gfdr_analysis STATIC
  fdr.cpp
  fourier_sum.cpp
  langevin_closed_form.cpp
  langevin_fit.cpp
  langevin_synthetic.cpp
  spectrum.cpp
  statistics.cpp
  step_response.cpp
  sum_rule.cpp
  two_bath_closed_form.cpp
  two_bath_synthetic.cpp
  velocity_distribution.cpp
  windowed_fdr.cpp
)
target_include_directories(gfdr_analysis PUBLIC ${PROJECT_SOURCE_DIR}/tools/lib)
target_link_libraries(gfdr_analysis PUBLIC gfdr_flags PRIVATE PkgConfig::FFTW3 GSL::gsl Eigen3::Eigen)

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
