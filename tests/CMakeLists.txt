# GoogleTest suite: a test file per unit, feature or command (docs/design.md, "Tests", says where
# each unit's tests are), each test case its own ctest entry. The files are linked into one
# executable per layer of the project, trigrasp_tests_<layer>, and a layer's files are compiled in
# batches, one translation unit per batch (CMake's unity build): under the sanitizers most of a
# test file's compile is the code generation of the GoogleTest, Eigen and standard-library
# templates it instantiates, which a batch does once for all its files.
if(TRIGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# trigrasp_add_test(NAME LAYER layer BATCH n LINKS library... [RUNS executable...])
#   LAYER  the executable it is linked into, trigrasp_tests_<layer>; a layer's files link the same
#          libraries, so that an executable loads no heavy library its tests do not call
#   BATCH  the translation unit of its layer it is compiled in. A batch's files share one
#          translation unit, so the names in their anonymous namespaces (helpers, constants,
#          fixtures) and their using-declarations must not clash: give a file whose helper has
#          the name of another file's helper another batch
#   LINKS  the libraries the test calls (besides GoogleTest and nlohmann_json)
#   RUNS   the command executables it runs; TRIGRASP_CLI is then the path of `trigrasp`
# A test whose libraries or executables are not built (an optional part switched off:
# TRIGRASP_BUILD_SMOOTH, TRIGRASP_BUILD_CLOUD) is left out.
set(TRIGRASP_LISTED_TESTS "")
function(trigrasp_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "LAYER;BATCH" "LINKS;RUNS")
  set(TRIGRASP_LISTED_TESTS ${TRIGRASP_LISTED_TESTS} ${name} PARENT_SCOPE)
  if(NOT T_LAYER OR NOT T_BATCH)
    message(FATAL_ERROR "trigrasp_add_test(${name}): LAYER and BATCH are required")
  endif()
  foreach(target IN LISTS T_LINKS T_RUNS)
    if(NOT TARGET ${target})
      return()
    endif()
  endforeach()
  set(executable trigrasp_tests_${T_LAYER})
  if(NOT TARGET ${executable})
    add_executable(${executable})
    trigrasp_target_defaults(${executable})
    set_target_properties(${executable} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    target_include_directories(${executable} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
    target_link_libraries(${executable} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main
                                                nlohmann_json::nlohmann_json)
    target_compile_definitions(${executable} PRIVATE
      TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      TRIGRASP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      TRIGRASP_BUILT_SMOOTH=$<BOOL:${TRIGRASP_BUILD_SMOOTH}>
      TRIGRASP_BUILT_CLOUD=$<BOOL:${TRIGRASP_BUILD_CLOUD}>
      TRIGRASP_BUILT_LABEL=$<BOOL:${TRIGRASP_BUILT_LABEL}>
      TRIGRASP_BUILT_SIMULATE=$<BOOL:${TRIGRASP_BUILT_SIMULATE}>)
    gtest_discover_tests(${executable} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  target_sources(${executable} PRIVATE ${name}.cpp)
  set_source_files_properties(${name}.cpp PROPERTIES UNITY_GROUP ${T_LAYER}_${T_BATCH})
  target_link_libraries(${executable} PRIVATE ${T_LINKS})
  if(T_RUNS)
    target_compile_definitions(${executable} PRIVATE TRIGRASP_CLI="$<TARGET_FILE:trigrasp_cli>")
    add_dependencies(${executable} ${T_RUNS})
  endif()
endfunction()

# The fuzzing harnesses: a library for fuzz_regression_test, libFuzzer executables with
# TRIGRASP_FUZZ.
add_subdirectory(fuzz)

if(TRIGRASP_BUILD_TESTS)
  # The core library's units.
  trigrasp_add_test(atomic_write_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(check_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(closest_point_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(contact_wrenches_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(fast_quality_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(format_number_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(friction_cone_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(grasp_model_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(grasp_quality_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(load_mesh_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(load_golden_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(mesh_repair_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(mesh_formats_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(mesh_corpus_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(repair_soup_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(max_min_step_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(min_norm_point_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(numeric_range_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(orientation_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(planner_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(qhull_quality_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(quality_gradient_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(polish_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(facet_planes_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(trace_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(sample_surface_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(soft_contact_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(max_span_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(fingertip_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(jaw_test LAYER core BATCH 5 LINKS trigrasp)
  trigrasp_add_test(surface_point_test LAYER core BATCH 1 LINKS trigrasp)
  trigrasp_add_test(triangle_mesh_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(worker_pool_test LAYER core BATCH 3 LINKS trigrasp)
  trigrasp_add_test(metric_test LAYER core BATCH 2 LINKS trigrasp)
  trigrasp_add_test(random_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(hull_facets_test LAYER core BATCH 1 LINKS trigrasp)
  # The optional parts and the dataset generator.
  trigrasp_add_test(cloud_normals_test LAYER cloud BATCH 1 LINKS trigrasp_cloud)
  trigrasp_add_test(cloud_surface_test LAYER cloud BATCH 1 LINKS trigrasp_cloud)
  trigrasp_add_test(datasets_test LAYER datasets BATCH 1 LINKS trigrasp_datasets)
  trigrasp_add_test(native_frames_test LAYER core BATCH 4 LINKS trigrasp)
  trigrasp_add_test(simulate_test LAYER simulate BATCH 1 LINKS trigrasp_app_simulate)
  trigrasp_add_test(simulate_jaw_test LAYER simulate BATCH 2 LINKS trigrasp_app_simulate RUNS trigrasp_cli)
  trigrasp_add_test(smooth_patch_test LAYER smooth BATCH 2 LINKS trigrasp_smooth)
  trigrasp_add_test(smooth_ipopt_test LAYER smooth BATCH 1 LINKS trigrasp_smooth RUNS trigrasp_cli trigrasp_smooth_cli)
  # The commands, run as a user runs them.
  trigrasp_add_test(flags_test LAYER app BATCH 1 LINKS trigrasp_cli_common)
  trigrasp_add_test(options_test LAYER app BATCH 1 LINKS trigrasp_app)
  trigrasp_add_test(robust_test LAYER app BATCH 1 LINKS trigrasp_app)
  trigrasp_add_test(cli_main_test LAYER cli BATCH 1 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_info_test LAYER cli BATCH 7 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_plan_test LAYER cli BATCH 2 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_quality_test LAYER cli BATCH 3 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_out_test LAYER cli BATCH 5 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_soft_test LAYER cli BATCH 5 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_hand_test LAYER cli BATCH 6 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_units_test LAYER cli BATCH 1 LINKS trigrasp RUNS trigrasp_cli)
  trigrasp_add_test(cli_golden_test LAYER cli BATCH 6 LINKS trigrasp RUNS ${TRIGRASP_CLI_EXECUTABLES})
  trigrasp_add_test(cloud_cli_test LAYER cli BATCH 4 LINKS trigrasp RUNS trigrasp_cli trigrasp_plan_cloud_cli)
  trigrasp_add_test(simulate_cli_test LAYER cli BATCH 4 LINKS trigrasp RUNS trigrasp_cli trigrasp_simulate_cli)
  trigrasp_add_test(fuzz_regression_test LAYER fuzz BATCH 1 LINKS trigrasp_fuzz_harnesses)

  # A test file without a line above would silently not be built.
  file(GLOB TRIGRASP_TEST_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(source ${TRIGRASP_TEST_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    if(NOT name IN_LIST TRIGRASP_LISTED_TESTS)
      message(FATAL_ERROR "tests/${source} has no trigrasp_add_test line in tests/CMakeLists.txt "
                          "(say there what it links)")
    endif()
  endforeach()
endif()

# Microbenchmarks, and evaluator_fingerprint (the fast evaluator's every result on a fixed set, to
# compare two builds byte for byte): built, never run by ctest.
find_package(benchmark QUIET)
if(TRIGRASP_BUILD_BENCHMARKS AND benchmark_FOUND)
  file(GLOB TRIGRASP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  foreach(source ${TRIGRASP_BENCH_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    trigrasp_target_defaults(${name})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE trigrasp benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(${name} PRIVATE Qhull::qhull_r)
  endforeach()
endif()
