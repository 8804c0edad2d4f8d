# The `trigrasp` command and the commands that are executables of their own.
#
# `trigrasp` (info, plan, plan-jaw, quality, sample) links the core library only, so that it starts in
# milliseconds; `trigrasp smooth` and `trigrasp plan-cloud` exec trigrasp-smooth (Ipopt, Ceres)
# and trigrasp-plan-cloud (PCL, VTK), which are put beside it in bin/ and installed beside it.

# What the commands share: argument parsing, the flag table, planning set-up, episode batches,
# mesh input and the JSON records.
add_library(trigrasp_cli_common STATIC
  args.cpp command.cpp episodes.cpp flags.cpp info_json.cpp mesh_episode.cpp mesh_input.cpp plan_common.cpp plan_json.cpp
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

# Every command executable, for the tests (which run `trigrasp` and through it the others) and
# for installation (side by side, where `trigrasp` looks for them).
set(TRIGRASP_CLI_EXECUTABLES ${TRIGRASP_CLI_EXECUTABLES} PARENT_SCOPE)
install(TARGETS ${TRIGRASP_CLI_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
