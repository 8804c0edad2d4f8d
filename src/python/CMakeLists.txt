# The `trigrasp` Python module (pybind11), built when pybind11 is found: into build/python/, so
# that PYTHONPATH=build/python python3 -c "import trigrasp" works from the build tree, and
# installed into the prefix's site-packages.
# NO_EXTRAS: no link-time optimisation (the work is in the static libraries, built without it).
pybind11_add_module(trigrasp_python MODULE NO_EXTRAS
  batch.cpp convert.cpp keywords.cpp mesh.cpp module.cpp plan.cpp quality.cpp)
set_target_properties(trigrasp_python PROPERTIES
  OUTPUT_NAME trigrasp
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
trigrasp_target_defaults(trigrasp_python)
trigrasp_sanitizer_build_unoptimised(trigrasp_python)
target_compile_definitions(trigrasp_python PRIVATE TRIGRASP_VERSION="${PROJECT_VERSION}")
# The application layer, not the command line's library: the module and the commands are two faces
# of it (docs/design.md, "Layers").
target_link_libraries(trigrasp_python PRIVATE trigrasp_app)
# The static libraries' symbols stay inside the module: not exported, so their calls bind
# directly instead of through the PLT: batch quality per grasp went from 1.01-1.14x the C++
# loop to 1.00-1.06x (tests/bench/bench_python_quality.py).
target_link_options(trigrasp_python PRIVATE -Wl,--exclude-libs,ALL)

# site-packages under the install prefix: the prefix scheme's path, named dist-packages when
# this Python is Debian's (whose sys.path lists /usr/local/lib/python3.X/dist-packages).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'); print(p.replace('site-packages', 'dist-packages') if 'dist-packages' in sysconfig.get_path('platlib') else p)"
  OUTPUT_VARIABLE TRIGRASP_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(TRIGRASP_PYTHON_INSTALL_DIR "${TRIGRASP_PYTHON_SITE}" CACHE STRING
    "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS trigrasp_python LIBRARY DESTINATION ${TRIGRASP_PYTHON_INSTALL_DIR})
