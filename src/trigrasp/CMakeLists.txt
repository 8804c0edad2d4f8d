# The core library: mesh, grasp, quality, planner. Public headers show Eigen and std only;
# CGAL, qhull and GLPK stay inside the .cpp files and link PRIVATE.
file(GLOB_RECURSE TRIGRASP_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/grasp/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/quality/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/planner/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trigrasp STATIC ${TRIGRASP_SOURCES})
add_library(trigrasp::trigrasp ALIAS trigrasp)
trigrasp_target_defaults(trigrasp)
target_include_directories(trigrasp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trigrasp
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE CGAL::CGAL Qhull::qhull_r GLPK::glpk)
set_target_properties(trigrasp PROPERTIES POSITION_INDEPENDENT_CODE ON)  # for the Python module
