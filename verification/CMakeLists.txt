# A case is a file in cases/ (its CaseInfo registered in cases.cpp); tests beside them end in
# _test.cpp.
file(GLOB case_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.cpp)
list(FILTER case_sources EXCLUDE REGEX "_test\\.cpp$")
add_executable(verify verify.cpp cases.cpp hard_disk_eos.cpp ${case_sources})
target_include_directories(verify PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(verify PRIVATE gfdr_measure gfdr_program nlohmann_json::nlohmann_json)
gfdr_plot_script(verify ${CMAKE_CURRENT_SOURCE_DIR}/plot_case.py)

# Every case at quick scale (label verification), then its outputs against golden_data/
# (label golden): a case is a golden folder with a compare.toml (golden-diff's options for it:
# which error estimates come from how many blocks, what has no error of its own, golden_data/
# README.md). Tested: every case passes against a run at another seed (label long, and the
# calibration's seeds).
file(GLOB golden_compare_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/golden_data/*/compare.toml)
set(golden_cases)
foreach(file ${golden_compare_files})
  get_filename_component(folder ${file} DIRECTORY)
  get_filename_component(case ${folder} NAME)
  list(APPEND golden_cases ${case})
endforeach()
foreach(case ${golden_cases})
  add_test(NAME verify_${case}
    COMMAND verify --case ${case} --quiet --threads 2 --out ${CMAKE_BINARY_DIR}/verify/${case})
  set_tests_properties(verify_${case} PROPERTIES LABELS verification FIXTURES_SETUP verify_${case})
  add_test(NAME golden_${case}
    COMMAND golden-diff ${CMAKE_BINARY_DIR}/verify/${case} ${PROJECT_SOURCE_DIR}/golden_data/${case})
  set_tests_properties(golden_${case} PROPERTIES LABELS golden FIXTURES_REQUIRED verify_${case})
  # On demand (label long, ~10 CPU min): another trajectory (seed 2) must pass the same
  # comparison, or the golden tests would fail on any other compiler or CPU.
  add_test(NAME verify_seed2_${case}
    COMMAND verify --case ${case} --seed 2 --quiet --threads 2
            --out ${CMAKE_BINARY_DIR}/verify_seed2/${case})
  set_tests_properties(verify_seed2_${case} PROPERTIES LABELS long FIXTURES_SETUP seed2_${case})
  add_test(NAME golden_seed2_${case}
    COMMAND golden-diff ${CMAKE_BINARY_DIR}/verify_seed2/${case}
            ${PROJECT_SOURCE_DIR}/golden_data/${case})
  set_tests_properties(golden_seed2_${case} PROPERTIES LABELS long FIXTURES_REQUIRED seed2_${case})
endforeach()

# The case-specific estimators' known answers.
gfdr_add_gtest(verify_unit_tests SOURCES cases/barometric_rate_test.cpp LIBS gfdr_measure LABELS unit)

# Calibration (calibrate.py): how often each check fails over many seeds against its design.
# The summarizer on a synthetic folder with known answers (label unit); the calibration itself
# on demand (label calibration, hours: ctest --test-dir build/release -L calibration), with
# its summary in the build folder (copy it to verification/ to publish it). verify by path, not
# $<TARGET_FILE>: tools/run_sanitizers.sh builds every target named so in a file with unit tests.
set(GFDR_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for the verification scripts")
add_test(NAME calibrate_summarizer COMMAND ${GFDR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_test.py)
set_tests_properties(calibrate_summarizer PROPERTIES LABELS unit)
add_test(NAME calibration
  COMMAND ${GFDR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate.py --verify ${CMAKE_CURRENT_BINARY_DIR}/verify
          --cases all --seeds 100 --threads 2 --out ${CMAKE_BINARY_DIR}/calibration
          --markdown ${CMAKE_BINARY_DIR}/calibration/CALIBRATION.md
          --json ${CMAKE_BINARY_DIR}/calibration/calibration.json --fail-on-violations)
set_tests_properties(calibration PROPERTIES LABELS calibration RUN_SERIAL TRUE TIMEOUT 172800
  FIXTURES_SETUP calibration_outputs)
# The golden tests over the same seeds (calibrate_golden.py), and its summarizer on known answers.
add_test(NAME golden_calibration
  COMMAND ${GFDR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_golden.py
          --golden-diff ${CMAKE_BINARY_DIR}/tools/golden-diff --calibration ${CMAKE_BINARY_DIR}/calibration
          --golden ${PROJECT_SOURCE_DIR}/golden_data
          --markdown ${CMAKE_BINARY_DIR}/calibration/GOLDEN_CALIBRATION.md
          --json ${CMAKE_BINARY_DIR}/calibration/golden_calibration.json)
set_tests_properties(golden_calibration PROPERTIES LABELS calibration FIXTURES_REQUIRED calibration_outputs)
add_test(NAME calibrate_golden_summarizer
  COMMAND ${GFDR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_golden_test.py
          ${CMAKE_BINARY_DIR}/tools/golden-diff)
set_tests_properties(calibrate_golden_summarizer PROPERTIES LABELS programs)

# Every case has golden data with its comparison options (verify by path: see above).
add_test(NAME golden_case_list
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_case_list_test.sh ${CMAKE_CURRENT_BINARY_DIR}/verify
          ${PROJECT_SOURCE_DIR}/golden_data)
set_tests_properties(golden_case_list PROPERTIES LABELS programs)
