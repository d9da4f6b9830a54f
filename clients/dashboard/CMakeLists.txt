# The web dashboard that wheelset-server serves with --http (issue 20): plain ES modules from
# src/ plus the vendored uPlot and ECharts builds, assembled into one static site directory.
# npm runs in the build tree only (never node_modules in the source tree), from the committed
# lock file and without install scripts.
find_program(WHEELSET_NPM npm)
if(NOT WHEELSET_NPM)
  message(FATAL_ERROR "npm not found: the dashboard (clients/dashboard) installs uPlot and ECharts "
                      "from its package-lock.json with npm. Install Debian's package nodejs "
                      "(apt-get install nodejs; on Debian 12 also the package npm), or set WHEELSET_NPM.")
endif()

set(dashboard_npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(dashboard_site_dir ${CMAKE_CURRENT_BINARY_DIR}/site)
set(dashboard_npm_stamp ${dashboard_npm_dir}/npm-ci.stamp)
set(dashboard_site_stamp ${CMAKE_CURRENT_BINARY_DIR}/site.stamp)

# npm ci from the lock: re-runs when package.json or the lock changes.
add_custom_command(
  OUTPUT ${dashboard_npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${dashboard_npm_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${dashboard_npm_dir}/
  COMMAND ${CMAKE_COMMAND} -E chdir ${dashboard_npm_dir}
          ${WHEELSET_NPM} ci --ignore-scripts --no-audit --no-fund
  COMMAND ${CMAKE_COMMAND} -E touch ${dashboard_npm_stamp}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Dashboard: npm ci (uPlot, ECharts) in ${dashboard_npm_dir}"
  VERBATIM)

# The site: every file of src/ plus vendor/ (the libraries and their licences); re-assembled
# when a source file (a new one too: CONFIGURE_DEPENDS) or the installed packages change.
file(GLOB_RECURSE dashboard_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
add_custom_command(
  OUTPUT ${dashboard_site_stamp}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/src
          -DNODE_MODULES=${dashboard_npm_dir}/node_modules -DSITE_DIR=${dashboard_site_dir}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/assemble_site.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${dashboard_site_stamp}
  DEPENDS ${dashboard_sources} ${dashboard_npm_stamp} ${CMAKE_CURRENT_SOURCE_DIR}/assemble_site.cmake
  COMMENT "Dashboard: assembling ${dashboard_site_dir}"
  VERBATIM)

add_custom_target(wheelset_dashboard ALL DEPENDS ${dashboard_site_stamp})

# For the server (its default --dashboard-dir in the build tree) and the install rules
# (install(DIRECTORY ${WHEELSET_DASHBOARD_SITE_DIR}/ ...)).
set(WHEELSET_DASHBOARD_SITE_DIR ${dashboard_site_dir} CACHE INTERNAL
    "The assembled dashboard site (static files) in the build tree")
