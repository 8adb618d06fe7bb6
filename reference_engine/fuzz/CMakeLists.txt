# Fuzz targets: libFuzzer harnesses for the scene and checkpoint readers, built only
# with clang and -DGFDR_FUZZ=ON (CXX=clang++); without it this file defines nothing else.
#
# The engine sources each harness needs are compiled into it (gfdr_engine itself is not built
# with -fsanitize=fuzzer-no-link), and toml++ is compiled header-only inside scene_fuzz so that
# the TOML parser is instrumented too (the system libtomlplusplus.so is not).
# CTest: fuzz_scene and fuzz_checkpoint (label fuzz) run each fuzzer for GFDR_FUZZ_SECONDS on a
# copy of corpus/ in the build tree; new inputs and crash files stay in the build tree.
option(GFDR_FUZZ "Build the libFuzzer targets and their CTest tests (clang only)" OFF)
if(NOT GFDR_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GFDR_FUZZ=ON needs clang (libFuzzer ships with it): configure with "
                      "CXX=clang++, not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(GFDR_FUZZ_SECONDS 60 CACHE STRING "Time budget of each fuzz test (seconds)")

set(fuzz_sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

# One way to add a fuzzer: its harness and engine sources, and its CTest test on its corpus.
function(gfdr_add_fuzzer name test_name corpus)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/reference_engine
                                             ${RANDOM123_INCLUDE_DIR})
  target_compile_options(${name} PRIVATE ${fuzz_sanitizers} -fno-omit-frame-pointer -g)
  target_link_options(${name} PRIVATE ${fuzz_sanitizers})

  # Copied at every build, so the fuzzer writes its finds into the build tree, never the source.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${corpus})
  add_custom_target(${name}_corpus
    COMMAND ${CMAKE_COMMAND} -E make_directory ${work}/corpus ${work}/artifacts
    COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}
            ${work}/corpus
    COMMENT "Seed corpus for ${name}")
  add_dependencies(${name} ${name}_corpus)

  # -timeout: one input taking longer than 10 s is a hang; -rss_limit_mb: an input that makes
  # the reader allocate more than 2 GB is a finding too (a checkpoint must not ask for memory
  # it does not hold).
  add_test(NAME ${test_name}
    COMMAND ${name} -max_total_time=${GFDR_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 -artifact_prefix=${work}/artifacts/ ${work}/corpus)
  math(EXPR budget "${GFDR_FUZZ_SECONDS} + 120")
  set_tests_properties(${test_name} PROPERTIES LABELS fuzz TIMEOUT ${budget}
    ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1;ASAN_OPTIONS=detect_leaks=1")
endfunction()

gfdr_add_fuzzer(scene_fuzz fuzz_scene scene
  SOURCES scene_fuzz.cpp ${PROJECT_SOURCE_DIR}/reference_engine/scene.cpp)
target_include_directories(scene_fuzz SYSTEM PRIVATE $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)

gfdr_add_fuzzer(checkpoint_fuzz fuzz_checkpoint checkpoint
  SOURCES checkpoint_fuzz.cpp ${PROJECT_SOURCE_DIR}/reference_engine/checkpoint.cpp)
