cmake_minimum_required(VERSION 3.25)
project(granular_fdr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GFDR_WERROR "Treat compiler warnings as errors" ON)
option(GFDR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

option(GFDR_ENGINE_ONLY "Configure only the engine and simulate: no GoogleTest, Google Benchmark, FFTW, GSL, Eigen or OpenMP needed" OFF)

# Our targets' flags, carried by the engine and analysis libraries (which every target of ours
# links) and by the tests: warnings, and results that do not depend on the CPU (no fused
# multiply-add contraction, never -ffast-math).
add_library(gfdr_flags INTERFACE)
target_compile_options(gfdr_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off
                                            $<$<BOOL:${GFDR_WERROR}>:-Werror>)
if(GFDR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(tomlplusplus CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
if(GFDR_ENGINE_ONLY)
  add_subdirectory(reference_engine)
  add_subdirectory(tools)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(GSL REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)

enable_testing()
include(GoogleTest)

# One way to add a GoogleTest executable: its sources, its libraries, its CTest labels
# (unit, physics, verification, golden, bench, soak, calibration).
function(gfdr_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} gfdr_flags GTest::gtest_main)
  list(GET ARG_LABELS 0 first_label)
  gtest_discover_tests(${name} PROPERTIES LABELS ${first_label} DISCOVERY_TIMEOUT 60)
  # A list does not survive discovery's properties: every label is set again afterwards, on the
  # list of the tests discovered (${name}_TESTS).
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
       "if(DEFINED ${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()

add_subdirectory(reference_engine)
add_subdirectory(tools)
add_subdirectory(verification)
add_subdirectory(benchmarks)
