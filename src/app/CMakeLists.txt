# The application layer (namespace trigrasp::app): what the command line and the Python module
# share and neither owns. The option descriptors of every command, the records every command
# writes and reads, and the running of episodes and batches. The core library links the trigrasp
# library and nlohmann_json only; the commands that need a heavy library have their app code in a
# target of their own, so that `trigrasp` and the Python module link none of them.
add_library(trigrasp_app STATIC
  batch.cpp files.cpp grasp_scores.cpp mesh_episodes.cpp mesh_input.cpp options.cpp planning_options.cpp planning_tables.cpp
  quality_lines.cpp records.cpp robust.cpp simulate.cpp view.cpp)
trigrasp_target_defaults(trigrasp_app)
trigrasp_sanitizer_build_unoptimised(trigrasp_app)
target_include_directories(trigrasp_app PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(trigrasp_app PUBLIC trigrasp nlohmann_json::nlohmann_json)
set_target_properties(trigrasp_app PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it

# `trigrasp smooth`: the Ipopt baseline's options, episodes and records.
if(TARGET trigrasp_smooth)
  add_library(trigrasp_app_smooth STATIC smooth.cpp)
  trigrasp_target_defaults(trigrasp_app_smooth)
  trigrasp_sanitizer_build_unoptimised(trigrasp_app_smooth)
  set_target_properties(trigrasp_app_smooth PROPERTIES POSITION_INDEPENDENT_CODE ON)  # trigrasp.smooth
  target_link_libraries(trigrasp_app_smooth PUBLIC trigrasp_app trigrasp_smooth)
endif()

# `trigrasp plan-cloud`: the point-cloud planner's options, episodes and records.
if(TARGET trigrasp_cloud)
  add_library(trigrasp_app_cloud STATIC cloud.cpp)
  trigrasp_target_defaults(trigrasp_app_cloud)
  trigrasp_sanitizer_build_unoptimised(trigrasp_app_cloud)
  set_target_properties(trigrasp_app_cloud PROPERTIES POSITION_INDEPENDENT_CODE ON)  # trigrasp.plan_cloud
  target_link_libraries(trigrasp_app_cloud PUBLIC trigrasp_app trigrasp_cloud)
endif()

# `trigrasp label`: HDF5 files per object (libhdf5, which `trigrasp` itself does not link).
if(TRIGRASP_BUILD_LABEL)
  find_package(HDF5 COMPONENTS C QUIET)
endif()
if(TRIGRASP_BUILD_LABEL AND HDF5_FOUND)
  add_library(trigrasp_app_label STATIC label.cpp label_grasps.cpp label_objects.cpp label_store.cpp
                                        label_physics.cpp label_view.cpp)
  trigrasp_target_defaults(trigrasp_app_label)
  trigrasp_sanitizer_build_unoptimised(trigrasp_app_label)
  set_target_properties(trigrasp_app_label PROPERTIES POSITION_INDEPENDENT_CODE ON)  # trigrasp.label
  target_include_directories(trigrasp_app_label SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(trigrasp_app_label PUBLIC trigrasp_app PRIVATE ${HDF5_LIBRARIES})
  set(TRIGRASP_BUILT_LABEL ON PARENT_SCOPE)
else()
  if(TRIGRASP_BUILD_LABEL)
    message(STATUS "HDF5 not found: trigrasp label is not built (apt-get install libhdf5-dev)")
  endif()
  set(TRIGRASP_BUILT_LABEL OFF PARENT_SCOPE)
endif()

# `trigrasp simulate`: grasps in physics (MuJoCo, Debian's libmujoco-dev), the prisms' walls by
# CGAL's AABB tree. Its options are in the core layer (simulate.cpp), so that the command line's
# --help and Python's keywords need no MuJoCo.
if(TRIGRASP_BUILD_SIMULATE)
  find_package(mujoco QUIET)
endif()
if(TRIGRASP_BUILD_SIMULATE AND mujoco_FOUND)
  add_library(trigrasp_app_simulate STATIC simulate_model.cpp simulate_physics.cpp simulate_run.cpp)
  trigrasp_target_defaults(trigrasp_app_simulate)
  target_link_libraries(trigrasp_app_simulate PUBLIC trigrasp_app PRIVATE mujoco::mujoco CGAL::CGAL)
  set_target_properties(trigrasp_app_simulate PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set(TRIGRASP_BUILT_SIMULATE ON PARENT_SCOPE)
else()
  if(TRIGRASP_BUILD_SIMULATE)
    message(STATUS "MuJoCo not found: trigrasp simulate is not built (apt-get install libmujoco-dev)")
  endif()
  set(TRIGRASP_BUILT_SIMULATE OFF PARENT_SCOPE)
endif()

# label --simulate: the labels checked in physics where MuJoCo is (label_physics.cpp).
if(TARGET trigrasp_app_label AND TARGET trigrasp_app_simulate)
  target_link_libraries(trigrasp_app_label PRIVATE trigrasp_app_simulate)
  target_compile_definitions(trigrasp_app_label PRIVATE TRIGRASP_LABEL_SIMULATE=1)
elseif(TARGET trigrasp_app_label)
  target_compile_definitions(trigrasp_app_label PRIVATE TRIGRASP_LABEL_SIMULATE=0)
endif()
