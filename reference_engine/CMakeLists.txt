# Version (git describe) refreshed at every build; compiler and flags fixed at configure time.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(GFDR_FLAGS_STRING "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} -ffp-contract=off")
configure_file(run_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/run_info.cpp @ONLY)
add_custom_target(gfdr_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "git describe")

add_library(gfdr_engine STATIC
  atomic_file.cpp
  checkpoint.cpp
  engine.cpp
  initial_state.cpp
  observers.cpp
  scene.cpp
  simulation.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/run_info.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(gfdr_engine gfdr_version)
# Included as "reference_engine/X.hpp"; the generated sources include their headers by name.
target_include_directories(gfdr_engine PUBLIC ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gfdr_engine PUBLIC gfdr_flags tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

if(GFDR_ENGINE_ONLY)
  return()
endif()
add_subdirectory(tests)
add_subdirectory(fuzz)
