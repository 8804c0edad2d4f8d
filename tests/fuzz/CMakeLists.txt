# The fuzzing harnesses (harnesses.h) are a library: fuzz_regression_test runs the seed corpus and
# every input that ever failed through them in the test suite. With TRIGRASP_FUZZ (clang, whose
# libFuzzer, ASan and UBSan instrument every project target) each is also an executable
# fuzz_<name>, which `./reproduce fuzz` runs.
add_library(trigrasp_fuzz_harnesses STATIC harnesses.cpp)
trigrasp_target_defaults(trigrasp_fuzz_harnesses)
target_include_directories(trigrasp_fuzz_harnesses PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trigrasp_fuzz_harnesses PUBLIC trigrasp_cli_common)
set(TRIGRASP_FUZZ_HARNESSES mesh_off mesh_obj mesh_stl mesh_ply patches quality options)
if(TARGET trigrasp_cloud)
  target_link_libraries(trigrasp_fuzz_harnesses PUBLIC trigrasp_cloud)
  target_compile_definitions(trigrasp_fuzz_harnesses PRIVATE TRIGRASP_FUZZ_CLOUD=1)
  list(APPEND TRIGRASP_FUZZ_HARNESSES cloud)
endif()

if(TRIGRASP_FUZZ)
  foreach(name IN LISTS TRIGRASP_FUZZ_HARNESSES)
    add_executable(fuzz_${name} fuzz_entry.cpp)
    trigrasp_target_defaults(fuzz_${name})
    target_compile_definitions(fuzz_${name} PRIVATE TRIGRASP_HARNESS="${name}")
    target_link_libraries(fuzz_${name} PRIVATE trigrasp_fuzz_harnesses)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
