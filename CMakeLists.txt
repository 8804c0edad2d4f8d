cmake_minimum_required(VERSION 3.25)
project(trigrasp VERSION 0.1.0 DESCRIPTION "Global grasp planning on triangle meshes" LANGUAGES C CXX)
# C is enabled because PCL's VTK dependency asks for MPI::MPI_C.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TRIGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRIGRASP_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)
option(TRIGRASP_BUILD_SMOOTH "Build the Ipopt smooth-surface baseline" ON)
option(TRIGRASP_BUILD_CLOUD "Build the PCL point-cloud variant" ON)
option(TRIGRASP_BUILD_LABEL "Build trigrasp label, the data-set labeller (when HDF5 is found)" ON)
option(TRIGRASP_BUILD_SIMULATE "Build trigrasp simulate, grasps in physics (when MuJoCo is found)" ON)
option(TRIGRASP_BUILD_PYTHON "Build the Python module (when pybind11 is found)" ON)
option(TRIGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRIGRASP_FUZZ "Build the libFuzzer harnesses (clang; ASan and UBSan on everything)" OFF)
if(TRIGRASP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRIGRASP_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
list(PREPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)  # before CGAL's FindGLPK
find_package(GLPK 4.65 REQUIRED)  # the polish's trust-region linear programs
if(TRIGRASP_BUILD_SMOOTH)
  find_package(Ceres REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
endif()
if(TRIGRASP_BUILD_CLOUD)
  find_package(PCL REQUIRED COMPONENTS common io search kdtree features)
endif()

# Warnings and sanitizers apply to the project's own targets only.
function(trigrasp_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(TRIGRASP_SANITIZE)
    # UBSan's null and alignment checks are left out: ASan reports a null or misaligned access
    # that faults (x86-64 faults only on aligned SIMD loads), and the two checks, put before
    # every access of Eigen's inlined code, more than double the build (81 s against 37 s for
    # qhull_quality_test.cpp). Every other UBSan check stays.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize=null,alignment -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(TRIGRASP_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# In the sanitizer build, targets whose speed the suite does not feel (the dataset generator,
# which the suite runs in under a second, the commands' JSON layer and the Python bindings) are
# compiled without optimisation: the generator's one CGAL file takes 144 s at -O1 and 70 s at
# -O0. The planner and the quality code (the trigrasp library) stay at the build type's level.
function(trigrasp_sanitizer_build_unoptimised target)
  if(TRIGRASP_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

add_subdirectory(src/trigrasp)
if(TRIGRASP_BUILD_SMOOTH)
  add_subdirectory(baselines/smooth_ipopt)
endif()
if(TRIGRASP_BUILD_CLOUD)
  add_subdirectory(src/cloud)
endif()
add_subdirectory(src/app)  # what the command line and the Python module share
add_subdirectory(src/cli)  # installs the command executables beside each other
add_subdirectory(src/viewer)  # the browser view's asset (three.js, npm), when Node.js is found
if(TRIGRASP_BUILD_PYTHON)
  # Debian's /usr/bin/python3 unless told otherwise (another python3 may come first on PATH).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(pybind11_FOUND AND Python_FOUND)
    add_subdirectory(src/python)
  else()
    message(STATUS "pybind11 or the Python headers not found: the Python module is not built")
  endif()
endif()
add_subdirectory(datasets)

if(TRIGRASP_BUILD_TESTS)
  enable_testing()
endif()
if(TRIGRASP_BUILD_TESTS OR TRIGRASP_BUILD_BENCHMARKS OR TRIGRASP_FUZZ)
  add_subdirectory(tests)
endif()

# Installation: the library, its public headers and a CMake package config (src/cli installs the
# commands).
include(CMakePackageConfigHelpers)
install(TARGETS trigrasp EXPORT trigraspTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The public headers only: a module's internal/ units are not part of the API (docs/design.md,
# "Layers"), and no public header includes one.
install(DIRECTORY src/trigrasp/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trigrasp
        FILES_MATCHING PATTERN "*.h" PATTERN "internal" EXCLUDE)
install(EXPORT trigraspTargets NAMESPACE trigrasp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trigrasp)
configure_package_config_file(src/trigrasp/trigraspConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/trigraspConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trigrasp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/trigraspConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trigraspConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/trigraspConfigVersion.cmake
              cmake/FindGLPK.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trigrasp)
