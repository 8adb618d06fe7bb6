# The measurement layer: independent realizations of the engine branched from one stationary
# state (ensemble), the checks' verdicts, column scenes, and the FDR measurements and reductions
# (spectrum, step response, sum rule, FDR in time) shared by verify, reproduce and the
# benchmarks. Include as "measure/X.hpp".
add_library(gfdr_measure STATIC
  check.cpp
  ensemble.cpp
  progress.cpp
  fdr_measurement.cpp
  fdr_reduction.cpp
  fdr_sum_rule.cpp
  fdr_time_domain.cpp)
target_include_directories(gfdr_measure PUBLIC ${PROJECT_SOURCE_DIR}/tools/lib)
target_link_libraries(gfdr_measure PUBLIC gfdr_engine gfdr_analysis GSL::gsl)

gfdr_add_gtest(measure_unit_tests SOURCES tests/fdr_measurement_test.cpp tests/ensemble_test.cpp
  LIBS gfdr_measure
  LABELS unit)
gfdr_add_gtest(check_unit_tests SOURCES tests/check_test.cpp LIBS gfdr_measure LABELS unit)

# Known answers of the FDR chain (fdr_reduction.hpp) on synthetic two-bath campaigns.
gfdr_add_gtest(fdr_known_answer_test
  SOURCES tests/fdr_reduction_test.cpp synthetic_campaign.cpp
  LIBS gfdr_measure LABELS unit)
# Known answers of the sum rule, the FDR in time and their pieces on the same campaigns.
gfdr_add_gtest(fdr_diagnostics_test
  SOURCES tests/fdr_sum_rule_test.cpp tests/fdr_time_domain_test.cpp synthetic_campaign.cpp
  LIBS gfdr_measure LABELS unit)
# The same diagnostics over many seeds, and every check's z at five named seeds (label
# calibration, ~6 min on one core).
gfdr_add_gtest(fdr_diagnostics_calibration_test
  SOURCES tests/fdr_diagnostics_calibration_test.cpp synthetic_campaign.cpp
  LIBS gfdr_measure LABELS calibration)
# The same chain over many seeds: its bias and the calibration of its errors (label
# calibration, ~3 min on one core; excluded from the default test preset).
gfdr_add_gtest(fdr_chain_calibration_test
  SOURCES tests/fdr_reduction_calibration_test.cpp synthetic_campaign.cpp
  LIBS gfdr_measure LABELS calibration)
