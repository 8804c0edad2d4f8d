# The dataset generator: the five paper objects built with CGAL (library trigrasp_datasets, shared
# with the tests, and the command build_meshes).
add_library(trigrasp_datasets STATIC datasets.cpp datasets.h)
trigrasp_target_defaults(trigrasp_datasets)
# Only trigrasp/error.h (header-only) is used from the library.
target_include_directories(trigrasp_datasets PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(trigrasp_datasets PRIVATE CGAL::CGAL Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(trigrasp_datasets PRIVATE
  TRIGRASP_DATASETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(build_meshes build_meshes.cpp)
trigrasp_target_defaults(build_meshes)
target_link_libraries(build_meshes PRIVATE trigrasp_datasets)
