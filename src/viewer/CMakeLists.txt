# The browser view's asset: viewer.js with three.js and its OrbitControls (from the npm registry,
# pinned by package-lock.json), bundled by esbuild (pinned there too) into one script,
# BUILD/share/trigrasp/viewer.js, which `trigrasp view` inlines into its pages; installed into
# PREFIX/share/trigrasp beside PREFIX/bin/trigrasp. Without Node.js and npm the rest builds and
# `trigrasp view` says what to install.
find_program(TRIGRASP_NODE node)
find_program(TRIGRASP_NPM npm)
if(NOT TRIGRASP_NODE OR NOT TRIGRASP_NPM)
  message(STATUS "Node.js or npm not found: the viewer asset is not built (trigrasp view needs "
                 "it; apt-get install nodejs npm)")
  return()
endif()

set(work ${CMAKE_CURRENT_BINARY_DIR})
set(asset ${PROJECT_BINARY_DIR}/share/trigrasp/viewer.js)
set(sources ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json)
add_custom_command(
  OUTPUT ${work}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${work}
  COMMAND ${TRIGRASP_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${work}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: three.js and esbuild as package-lock.json pins them")
add_custom_command(
  OUTPUT ${asset}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js ${work}/viewer.js
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/trigrasp
  COMMAND ${work}/node_modules/.bin/esbuild ${work}/viewer.js --bundle --minify --format=iife
          --legal-comments=eof --log-level=warning --outfile=${asset}
  WORKING_DIRECTORY ${work}
  DEPENDS ${sources} ${work}/node_modules/.package-lock.json
  COMMENT "esbuild: the viewer asset share/trigrasp/viewer.js")
add_custom_target(trigrasp_viewer ALL DEPENDS ${asset})
install(FILES ${asset} DESTINATION ${CMAKE_INSTALL_DATADIR}/trigrasp)
