# The `trigrasp` Python package (pybind11), built when pybind11 is found: into build/python/trigrasp/,
# so that PYTHONPATH=build/python python3 -c "import trigrasp" works from the build tree, and
# installed into the prefix's site-packages.
#
# The package is trigrasp/__init__.py over extension modules: _core (the mesh, plan, plan_jaw,
# sample, quality, min_mu, view; the trigrasp library and the core application layer only), and
# one module per command whose library is heavy, _smooth (Ipopt), _cloud (PCL) and _label (HDF5),
# each imported by __init__.py when its function is first used, so that `import trigrasp` loads
# none of those libraries and a build without one still imports (docs/design.md, "Layers").

# What every extension module shares: keywords from option tables, numpy conversions, batches that
# release the GIL, the errors' translation. Hidden like the modules' own code.
add_library(trigrasp_python_common STATIC batch.cpp convert.cpp errors.cpp keywords.cpp
                                          record_result.cpp)
trigrasp_target_defaults(trigrasp_python_common)
trigrasp_sanitizer_build_unoptimised(trigrasp_python_common)
target_link_libraries(trigrasp_python_common PUBLIC pybind11::pybind11 trigrasp_app)
set_target_properties(trigrasp_python_common PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

set(TRIGRASP_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/trigrasp)

# trigrasp_python_module(TARGET NAME SOURCES... LIBRARIES ...): the extension module trigrasp.NAME.
function(trigrasp_python_module target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  # NO_EXTRAS: no link-time optimisation (the work is in the static libraries, built without it).
  pybind11_add_module(${target} MODULE NO_EXTRAS ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${TRIGRASP_PYTHON_PACKAGE_DIR})
  trigrasp_target_defaults(${target})
  trigrasp_sanitizer_build_unoptimised(${target})
  target_compile_definitions(${target} PRIVATE TRIGRASP_VERSION="${PROJECT_VERSION}")
  # The application layer, not the command line's library: the module and the commands are two
  # faces of it (docs/design.md, "Layers").
  target_link_libraries(${target} PRIVATE trigrasp_python_common ${ARG_LIBRARIES})
  # The static libraries' symbols stay inside the module: not exported, so their calls bind
  # directly instead of through the PLT (tests/bench/bench_python_quality.py compares batch
  # quality per grasp with the C++ loop).
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL)
  install(TARGETS ${target} LIBRARY DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR}/trigrasp)
  add_dependencies(trigrasp_python ${target})
endfunction()

# site-packages under the install prefix: the prefix scheme's path, named dist-packages when
# this Python is Debian's (whose sys.path lists /usr/local/lib/python3.X/dist-packages).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'); print(p.replace('site-packages', 'dist-packages') if 'dist-packages' in sysconfig.get_path('platlib') else p)"
  OUTPUT_VARIABLE TRIGRASP_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(TRIGRASP_PYTHON_INSTALL_DIR "${TRIGRASP_PYTHON_SITE}" CACHE STRING
    "Where cmake --install puts the Python package, relative to the prefix")

# `trigrasp_python` builds the package: __init__.py and every extension module of this build.
add_custom_target(trigrasp_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TRIGRASP_PYTHON_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/trigrasp/__init__.py
          ${TRIGRASP_PYTHON_PACKAGE_DIR}/__init__.py
  COMMENT "the trigrasp Python package in ${TRIGRASP_PYTHON_PACKAGE_DIR}")
# What __init__.py needs to know of the build: the reference BLAS and LAPACK of smooth
# (_build.py.in says why), found where baselines/smooth_ipopt finds them.
set(TRIGRASP_PYTHON_SMOOTH_PRELOAD "")
if(TARGET trigrasp_app_smooth)
  foreach(lib blas/libblas.so.3 lapack/liblapack.so.3)
    set(path /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/${lib})
    if(CMAKE_LIBRARY_ARCHITECTURE AND EXISTS ${path})
      string(APPEND TRIGRASP_PYTHON_SMOOTH_PRELOAD "\"${path}\", ")
    endif()
  endforeach()
endif()
configure_file(trigrasp/_build.py.in ${TRIGRASP_PYTHON_PACKAGE_DIR}/_build.py @ONLY)
install(FILES trigrasp/__init__.py ${TRIGRASP_PYTHON_PACKAGE_DIR}/_build.py
        DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR}/trigrasp)

trigrasp_python_module(trigrasp_python_core _core
  SOURCES labels.cpp mesh.cpp module.cpp plan.cpp quality.cpp simulate.cpp view.cpp)
if(TARGET trigrasp_app_smooth)
  trigrasp_python_module(trigrasp_python_smooth _smooth SOURCES smooth.cpp
                         LIBRARIES trigrasp_app_smooth)
endif()
if(TARGET trigrasp_app_cloud)
  trigrasp_python_module(trigrasp_python_cloud _cloud SOURCES cloud.cpp
                         LIBRARIES trigrasp_app_cloud)
endif()
if(TARGET trigrasp_app_label)
  trigrasp_python_module(trigrasp_python_label _label SOURCES label.cpp
                         LIBRARIES trigrasp_app_label)
endif()

# trigrasp.simulate's run, a module of its own beside the package (MuJoCo), which trigrasp imports
# on the first call: `import trigrasp` loads no MuJoCo, and works on a build without it.
if(TARGET trigrasp_app_simulate)
  pybind11_add_module(trigrasp_simulate_python MODULE NO_EXTRAS
    simulate_module.cpp simulate.cpp convert.cpp keywords.cpp)
  set_target_properties(trigrasp_simulate_python PROPERTIES
    OUTPUT_NAME trigrasp_simulate
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  trigrasp_target_defaults(trigrasp_simulate_python)
  trigrasp_sanitizer_build_unoptimised(trigrasp_simulate_python)
  target_link_libraries(trigrasp_simulate_python PRIVATE trigrasp_app_simulate)
  target_link_options(trigrasp_simulate_python PRIVATE -Wl,--exclude-libs,ALL)
  install(TARGETS trigrasp_simulate_python LIBRARY DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR})
endif()
