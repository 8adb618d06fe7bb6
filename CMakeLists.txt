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

# Results must not depend on the CPU: no fused multiply-add contraction, never -ffast-math.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(GFDR_WERROR)
  add_compile_options(-Werror)
endif()
if(GFDR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(GSL REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

enable_testing()
include(GoogleTest)

# One way to add a GoogleTest executable: its sources, its libraries, its CTest labels
# (unit, verification, golden, bench, soak).
function(gfdr_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# For working on the analysis layer alone (it does not depend on the engine).
option(GFDR_ANALYSIS_ONLY "Configure only the analysis library, run_io and analyze" OFF)
if(GFDR_ANALYSIS_ONLY)
  add_subdirectory(tools/lib)
  add_subdirectory(tools/analyze)
  return()
endif()

add_subdirectory(reference_engine)
add_subdirectory(tools)
add_subdirectory(verification)
add_subdirectory(benchmarks)
