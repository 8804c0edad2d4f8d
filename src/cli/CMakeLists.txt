# The `trigrasp` command and the commands that are executables of their own.
#
# `trigrasp` (info, plan, plan-jaw, quality, sample) links the core library only, so that it starts in
# milliseconds; `trigrasp smooth` and `trigrasp plan-cloud` exec trigrasp-smooth (Ipopt, Ceres)
# and trigrasp-plan-cloud (PCL, VTK), which are put beside it in bin/ and installed beside it.

# What the commands share: argument parsing, the flag table, planning set-up, episode batches,
# mesh input and the JSON records.
add_library(trigrasp_cli_common STATIC
  args.cpp command.cpp episodes.cpp flags.cpp info_json.cpp jaw_episode.cpp mesh_episode.cpp mesh_input.cpp plan_common.cpp plan_json.cpp
  quality_lines.cpp)
trigrasp_target_defaults(trigrasp_cli_common)
trigrasp_sanitizer_build_unoptimised(trigrasp_cli_common)
target_include_directories(trigrasp_cli_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(trigrasp_cli_common PUBLIC trigrasp nlohmann_json::nlohmann_json)
set_target_properties(trigrasp_cli_common PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it

add_executable(trigrasp_cli main.cpp info.cpp plan.cpp plan_jaw.cpp quality.cpp view.cpp)
set_target_properties(trigrasp_cli PROPERTIES OUTPUT_NAME trigrasp)
trigrasp_target_defaults(trigrasp_cli)
target_link_libraries(trigrasp_cli PRIVATE trigrasp_cli_common)
# Only whether the parts were built: `trigrasp` links neither.
target_compile_definitions(trigrasp_cli PRIVATE
  TRIGRASP_BUILT_SMOOTH=$<BOOL:${TRIGRASP_BUILD_SMOOTH}>
  TRIGRASP_BUILT_CLOUD=$<BOOL:${TRIGRASP_BUILD_CLOUD}>)
set(TRIGRASP_CLI_EXECUTABLES trigrasp_cli)

if(TRIGRASP_BUILD_SMOOTH)
  add_executable(trigrasp_smooth_cli smooth.cpp)
  set_target_properties(trigrasp_smooth_cli PROPERTIES OUTPUT_NAME trigrasp-smooth)
  trigrasp_target_defaults(trigrasp_smooth_cli)
  target_link_libraries(trigrasp_smooth_cli PRIVATE trigrasp_cli_common trigrasp_smooth)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_smooth_cli)
endif()

if(TRIGRASP_BUILD_CLOUD)
  add_executable(trigrasp_plan_cloud_cli plan_cloud.cpp)
  set_target_properties(trigrasp_plan_cloud_cli PROPERTIES OUTPUT_NAME trigrasp-plan-cloud)
  trigrasp_target_defaults(trigrasp_plan_cloud_cli)
  target_link_libraries(trigrasp_plan_cloud_cli PRIVATE trigrasp_cli_common trigrasp_cloud)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_plan_cloud_cli)
endif()

# `trigrasp label`: HDF5 files per object (libhdf5, which `trigrasp` itself does not link).
if(TRIGRASP_BUILD_LABEL)
  find_package(HDF5 COMPONENTS C QUIET)
endif()
if(TRIGRASP_BUILD_LABEL AND HDF5_FOUND)
  add_executable(trigrasp_label_cli label.cpp label_store.cpp)
  set_target_properties(trigrasp_label_cli PROPERTIES OUTPUT_NAME trigrasp-label)
  trigrasp_target_defaults(trigrasp_label_cli)
  target_include_directories(trigrasp_label_cli SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(trigrasp_label_cli PRIVATE trigrasp_cli_common ${HDF5_LIBRARIES})
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_label_cli)
  set(TRIGRASP_BUILT_LABEL ON)
else()
  if(TRIGRASP_BUILD_LABEL)
    message(STATUS "HDF5 not found: trigrasp label is not built (apt-get install libhdf5-dev)")
  endif()
  set(TRIGRASP_BUILT_LABEL OFF)
endif()
target_compile_definitions(trigrasp_cli PRIVATE TRIGRASP_BUILT_LABEL=$<BOOL:${TRIGRASP_BUILT_LABEL}>)
set(TRIGRASP_BUILT_LABEL ${TRIGRASP_BUILT_LABEL} PARENT_SCOPE)  # for the tests

# Every command executable, for the tests (which run `trigrasp` and through it the others) and
# for installation (side by side, where `trigrasp` looks for them).
set(TRIGRASP_CLI_EXECUTABLES ${TRIGRASP_CLI_EXECUTABLES} PARENT_SCOPE)
install(TARGETS ${TRIGRASP_CLI_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
