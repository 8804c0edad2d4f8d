# GoogleTest suite: one executable per tests/<unit>_test.cpp, each test case its own ctest entry.
if(TRIGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

function(trigrasp_add_test source)
  get_filename_component(name ${source} NAME_WE)
  # The tests of an optional part (smooth_*: Ipopt and Ceres, cloud_*: PCL, datasets_*: the CGAL
  # generator) link it, and are left out when it is not built (TRIGRASP_BUILD_SMOOTH, _CLOUD).
  set(part_library "")
  foreach(part smooth cloud datasets)
    if(name MATCHES "^${part}_")
      if(NOT TARGET trigrasp_${part})
        return()
      endif()
      set(part_library trigrasp_${part})
    endif()
  endforeach()
  add_executable(${name} ${source})
  trigrasp_target_defaults(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE trigrasp GTest::gtest GTest::gmock GTest::gtest_main
                                        nlohmann_json::nlohmann_json)
  if(part_library)
    target_link_libraries(${name} PRIVATE ${part_library})
  endif()
  target_compile_definitions(${name} PRIVATE
    TRIGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRIGRASP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TRIGRASP_CLI="$<TARGET_FILE:trigrasp_cli>"
    TRIGRASP_BUILT_SMOOTH=$<BOOL:${TRIGRASP_BUILD_SMOOTH}>
    TRIGRASP_BUILT_CLOUD=$<BOOL:${TRIGRASP_BUILD_CLOUD}>)
  # `trigrasp` runs the commands that are executables of their own.
  add_dependencies(${name} ${TRIGRASP_CLI_EXECUTABLES})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

if(TRIGRASP_BUILD_TESTS)
  file(GLOB TRIGRASP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(source ${TRIGRASP_TEST_SOURCES})
    trigrasp_add_test(${source})
  endforeach()
endif()

# Microbenchmarks: built, never run by ctest.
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
