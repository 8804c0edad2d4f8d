# The dataset generator: the five paper objects built with CGAL (library trigrasp_datasets, shared
# with the tests, and the command build_meshes).
add_library(trigrasp_datasets STATIC datasets.cpp datasets.h)
trigrasp_target_defaults(trigrasp_datasets)
trigrasp_sanitizer_build_unoptimised(trigrasp_datasets)
target_include_directories(trigrasp_datasets PUBLIC ${PROJECT_SOURCE_DIR})
# From the core library: InputError, the atomic file writer and the number formatting.
target_link_libraries(trigrasp_datasets
  PUBLIC trigrasp
  PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
target_compile_definitions(trigrasp_datasets PRIVATE
  TRIGRASP_DATASETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(build_meshes build_meshes.cpp)
trigrasp_target_defaults(build_meshes)
target_link_libraries(build_meshes PRIVATE trigrasp_datasets)
