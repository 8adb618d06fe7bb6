add_executable(simulate simulate.cpp)
target_link_libraries(simulate PRIVATE gfdr_engine CLI11::CLI11)

add_subdirectory(analysis)

add_executable(golden-diff golden_diff.cpp)
target_link_libraries(golden-diff PRIVATE CLI11::CLI11)
add_subdirectory(reproduce)
