# The planner on point clouds (PCL): loading and sampling clouds, normal estimation and outward
# orientation, and the GraspSurface that Algorithm 1 walks on. Public headers show Eigen and std
# only; PCL links PRIVATE.
file(GLOB TRIGRASP_CLOUD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trigrasp_cloud STATIC ${TRIGRASP_CLOUD_SOURCES})
trigrasp_target_defaults(trigrasp_cloud)
target_include_directories(trigrasp_cloud PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_include_directories(trigrasp_cloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(trigrasp_cloud PRIVATE ${PCL_DEFINITIONS})
# PCL's io and features targets carry VTK in their link interface, and VTK::mpi fails to generate
# without MPI; the two libraries are linked by file instead (their own dependencies resolve
# through the shared objects), the others by target.
target_link_libraries(trigrasp_cloud PUBLIC trigrasp
  PRIVATE ${PCL_IO_LIBRARY} ${PCL_FEATURES_LIBRARY} pcl_common pcl_search pcl_kdtree FLANN::FLANN)
set_target_properties(trigrasp_cloud PROPERTIES POSITION_INDEPENDENT_CODE ON)
