# The `trigrasp` command and the commands that are executables of their own.
#
# `trigrasp` (info, plan, plan-jaw, quality, sample, view) links the core library and the core
# application layer only, so that it starts in milliseconds; `trigrasp smooth`, `trigrasp
# plan-cloud`, `trigrasp label` and `trigrasp simulate` exec trigrasp-smooth (Ipopt, Ceres),
# trigrasp-plan-cloud (PCL, VTK), trigrasp-label (HDF5) and trigrasp-simulate (MuJoCo), which are put beside it in bin/ and installed beside it.

# The command line's own part: argument parsing, the flags of an option table, --help, and the
# subcommands' entry.
add_library(trigrasp_cli_common STATIC args.cpp command.cpp flags.cpp)
trigrasp_target_defaults(trigrasp_cli_common)
trigrasp_sanitizer_build_unoptimised(trigrasp_cli_common)
target_include_directories(trigrasp_cli_common PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(trigrasp_cli_common PUBLIC trigrasp_app)

add_executable(trigrasp_cli main.cpp info.cpp plan.cpp quality.cpp view.cpp)
set_target_properties(trigrasp_cli PROPERTIES OUTPUT_NAME trigrasp)
trigrasp_target_defaults(trigrasp_cli)
target_link_libraries(trigrasp_cli PRIVATE trigrasp_cli_common)
# Only whether the parts were built: `trigrasp` links neither.
target_compile_definitions(trigrasp_cli PRIVATE
  TRIGRASP_BUILT_SMOOTH=$<BOOL:${TRIGRASP_BUILD_SMOOTH}>
  TRIGRASP_BUILT_CLOUD=$<BOOL:${TRIGRASP_BUILD_CLOUD}>
  TRIGRASP_BUILT_LABEL=$<BOOL:${TRIGRASP_BUILT_LABEL}>
  TRIGRASP_BUILT_SIMULATE=$<BOOL:${TRIGRASP_BUILT_SIMULATE}>)
set(TRIGRASP_CLI_EXECUTABLES trigrasp_cli)

if(TARGET trigrasp_app_smooth)
  add_executable(trigrasp_smooth_cli smooth.cpp)
  set_target_properties(trigrasp_smooth_cli PROPERTIES OUTPUT_NAME trigrasp-smooth)
  trigrasp_target_defaults(trigrasp_smooth_cli)
  target_link_libraries(trigrasp_smooth_cli PRIVATE trigrasp_cli_common trigrasp_app_smooth)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_smooth_cli)
endif()

if(TARGET trigrasp_app_cloud)
  add_executable(trigrasp_plan_cloud_cli plan_cloud.cpp)
  set_target_properties(trigrasp_plan_cloud_cli PROPERTIES OUTPUT_NAME trigrasp-plan-cloud)
  trigrasp_target_defaults(trigrasp_plan_cloud_cli)
  target_link_libraries(trigrasp_plan_cloud_cli PRIVATE trigrasp_cli_common trigrasp_app_cloud)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_plan_cloud_cli)
endif()

if(TARGET trigrasp_app_label)
  add_executable(trigrasp_label_cli label.cpp view_labels.cpp)
  set_target_properties(trigrasp_label_cli PROPERTIES OUTPUT_NAME trigrasp-label)
  trigrasp_target_defaults(trigrasp_label_cli)
  target_link_libraries(trigrasp_label_cli PRIVATE trigrasp_cli_common trigrasp_app_label)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_label_cli)
endif()

if(TARGET trigrasp_app_simulate)
  add_executable(trigrasp_simulate_cli simulate.cpp)
  set_target_properties(trigrasp_simulate_cli PROPERTIES OUTPUT_NAME trigrasp-simulate)
  trigrasp_target_defaults(trigrasp_simulate_cli)
  target_link_libraries(trigrasp_simulate_cli PRIVATE trigrasp_cli_common trigrasp_app_simulate)
  list(APPEND TRIGRASP_CLI_EXECUTABLES trigrasp_simulate_cli)
endif()

# Every command executable, for the tests (which run `trigrasp` and through it the others) and
# for installation (side by side, where `trigrasp` looks for them).
set(TRIGRASP_CLI_EXECUTABLES ${TRIGRASP_CLI_EXECUTABLES} PARENT_SCOPE)
install(TARGETS ${TRIGRASP_CLI_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
