# The smooth-surface baseline: contacts restricted to analytic patches (planes, cylinders, spheres,
# bicubic Bezier patches), optimised with Ipopt; Ceres projects mesh points onto their patches.
# Public headers (smooth_ipopt/*.h) show Eigen and std only; Ipopt, Ceres and nlohmann_json stay
# inside the .cpp files.
file(GLOB TRIGRASP_SMOOTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trigrasp_smooth STATIC ${TRIGRASP_SMOOTH_SOURCES})
trigrasp_target_defaults(trigrasp_smooth)
target_include_directories(trigrasp_smooth PUBLIC ${PROJECT_SOURCE_DIR}/baselines)
target_link_libraries(trigrasp_smooth
  PUBLIC trigrasp
  PRIVATE PkgConfig::IPOPT Ceres::ceres nlohmann_json::nlohmann_json)
set_target_properties(trigrasp_smooth PROPERTIES POSITION_INDEPENDENT_CODE ON)
