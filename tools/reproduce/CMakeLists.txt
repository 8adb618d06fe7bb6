# reproduce: the paper's figures from resumable ensembles on OpenMP threads and MPI ranks.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI COMPONENTS CXX)

add_executable(reproduce reproduce.cpp plan.cpp campaign.cpp figures.cpp realization_file.cpp)
target_link_libraries(reproduce PRIVATE gfdr_measure OpenMP::OpenMP_CXX CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(reproduce PRIVATE GFDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(MPI_CXX_FOUND)
  target_link_libraries(reproduce PRIVATE MPI::MPI_CXX)
  target_compile_definitions(reproduce PRIVATE GFDR_WITH_MPI)
endif()
