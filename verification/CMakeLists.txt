# The ensemble runner and the FDR measurements, shared by verify and reproduce.
add_library(gfdr_measure STATIC
  check.cpp
  ensemble.cpp
  progress.cpp
  cases/fdr_measurement.cpp)
target_include_directories(gfdr_measure PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/cases)
target_link_libraries(gfdr_measure PUBLIC gfdr_engine gfdr_analysis GSL::gsl)

add_executable(verify
  verify.cpp
  cases.cpp
  hard_disk_eos.cpp
  cases/boltzmann_profile.cpp
  cases/equipartition_r1.cpp
  cases/steady_state_balance.cpp
  cases/stability.cpp
  cases/response_linearity.cpp
  cases/r1_equilibrium.cpp
  cases/scaling_collapse_g.cpp)
target_include_directories(verify PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(verify PRIVATE gfdr_measure CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(verify PRIVATE GFDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every case at quick scale (label verification), then its outputs against golden_data/
# (label golden): statistical comparison using the stored errors; derived z columns skipped.
foreach(case r1_equilibrium boltzmann_profile equipartition_r1 scaling_collapse_g steady_state_balance stability)
  add_test(NAME verify_${case}
    COMMAND verify --case ${case} --quiet --threads 2 --out ${CMAKE_BINARY_DIR}/verify/${case})
  set_tests_properties(verify_${case} PROPERTIES LABELS verification FIXTURES_SETUP verify_${case})
  add_test(NAME golden_${case}
    COMMAND golden-diff ${CMAKE_BINARY_DIR}/verify/${case} ${PROJECT_SOURCE_DIR}/golden_data/${case}
            --skip z --skip z_score)
  set_tests_properties(golden_${case} PROPERTIES LABELS golden FIXTURES_REQUIRED verify_${case})
endforeach()
