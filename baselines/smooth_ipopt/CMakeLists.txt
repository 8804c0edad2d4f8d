# The smooth-surface baseline: contacts restricted to analytic patches (planes, cylinders, spheres,
# bicubic Bezier patches), optimised with Ipopt; Ceres projects mesh points onto their patches.
# Public headers (smooth_ipopt/*.h) show Eigen and std only; Ipopt, Ceres and nlohmann_json stay
# inside the .cpp files.
file(GLOB TRIGRASP_SMOOTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trigrasp_smooth STATIC ${TRIGRASP_SMOOTH_SOURCES})
trigrasp_target_defaults(trigrasp_smooth)
target_include_directories(trigrasp_smooth PUBLIC ${PROJECT_SOURCE_DIR}/baselines)
# Ipopt's linear solver (MUMPS) and Ceres call BLAS, and Debian's Ceres installs ATLAS, which
# becomes the system's libblas.so.3 and which Ceres links as libf77blas: ATLAS rounds differently
# depending on where its arrays lie in memory, so an Ipopt solve at one of Q's kinks followed those
# last bits and the same seed could end on another path. The reference BLAS rounds the same way
# wherever its arrays lie. Whatever links the baseline therefore loads it before Ceres's libraries
# (the first library loaded that defines a symbol is the one every caller binds to) and finds it
# by a DT_RPATH, which (unlike DT_RUNPATH) also serves the libraries that Ipopt and MUMPS load.
set(TRIGRASP_REFERENCE_BLAS_DIRS "")
foreach(dir /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/blas /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/lapack)
  if(CMAKE_LIBRARY_ARCHITECTURE AND EXISTS ${dir})
    list(APPEND TRIGRASP_REFERENCE_BLAS_DIRS ${dir})
  endif()
endforeach()
set(TRIGRASP_REFERENCE_BLAS "")
if(TRIGRASP_REFERENCE_BLAS_DIRS)
  list(GET TRIGRASP_REFERENCE_BLAS_DIRS 0 blas_dir)
  set(TRIGRASP_REFERENCE_BLAS ${blas_dir}/libblas.so.3)
  list(JOIN TRIGRASP_REFERENCE_BLAS_DIRS ":" rpath)
  # As the first library on the link line, whether or not the linker sees a use of it.
  set(TRIGRASP_REFERENCE_BLAS_LINK_OPTIONS "LINKER:--push-state,--no-as-needed"
      ${TRIGRASP_REFERENCE_BLAS} "LINKER:--pop-state" "LINKER:--disable-new-dtags"
      "LINKER:-rpath,${rpath}")
else()
  message(STATUS "The reference BLAS (libblas3, liblapack3) was not found: the smooth baseline's "
                 "paths may depend on the memory layout under an optimised BLAS")
endif()

target_link_libraries(trigrasp_smooth
  PUBLIC trigrasp
  PRIVATE PkgConfig::IPOPT Ceres::ceres nlohmann_json::nlohmann_json)
set_target_properties(trigrasp_smooth PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TRIGRASP_REFERENCE_BLAS_LINK_OPTIONS)
  target_link_options(trigrasp_smooth INTERFACE ${TRIGRASP_REFERENCE_BLAS_LINK_OPTIONS})
endif()

# MUMPS 5.5 computes, at the end of every call, the size of a saved instance (for a save that Ipopt
# never makes) by comparing the names of its structure's members as strings: on the baseline's
# small systems that costs more than the linear algebra. mumps/skip_save_size.cpp replaces the
# routine in every program that links the baseline (the objects of an OBJECT library, always
# linked), exported so that MUMPS's call through its PLT binds to it. Its signature is MUMPS 5.5's:
# with another MUMPS the program keeps MUMPS's own.
set(TRIGRASP_MUMPS_VERSION "")
find_file(TRIGRASP_DMUMPS_HEADER dmumps_c.h PATH_SUFFIXES mumps mumps_seq)
if(TRIGRASP_DMUMPS_HEADER)
  file(STRINGS ${TRIGRASP_DMUMPS_HEADER} version_line REGEX "^#define MUMPS_VERSION \"")
  string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" TRIGRASP_MUMPS_VERSION "${version_line}")
endif()
if(TRIGRASP_MUMPS_VERSION MATCHES "^5\\.5\\.")
  add_library(trigrasp_smooth_mumps OBJECT mumps/skip_save_size.cpp)
  trigrasp_target_defaults(trigrasp_smooth_mumps)
  set_target_properties(trigrasp_smooth_mumps PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(trigrasp_smooth INTERFACE $<TARGET_OBJECTS:trigrasp_smooth_mumps>)
  add_dependencies(trigrasp_smooth trigrasp_smooth_mumps)
  target_link_options(trigrasp_smooth INTERFACE
    "LINKER:--export-dynamic-symbol=__dmumps_save_restore_MOD_dmumps_compute_memory_save"
    "LINKER:--export-dynamic-symbol=trigrasp_smooth_skips_mumps_save_size")
  target_compile_definitions(trigrasp_smooth INTERFACE TRIGRASP_SMOOTH_SKIPS_MUMPS_SAVE_SIZE=1)
else()
  message(STATUS "MUMPS ${TRIGRASP_MUMPS_VERSION} (not 5.5): the smooth baseline keeps MUMPS's "
                 "save-size computation")
endif()
