# The web dashboard that wheelset-server serves with --http (issue 20): plain ES modules from
# src/ plus uPlot's build and our ECharts bundle (bundles/echarts.js, by esbuild), assembled into
# one static site directory. npm runs in the build tree only (never node_modules in the source
# tree), from the committed lock file and without install scripts.
find_program(WHEELSET_NODE NAMES node nodejs)
if(NOT WHEELSET_NODE)
  message(FATAL_ERROR "node not found: the dashboard's ECharts bundle is built by esbuild under "
                      "Node.js. Install Debian's package nodejs, or set WHEELSET_NODE.")
endif()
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
  COMMENT "Dashboard: npm ci (uPlot, ECharts, esbuild) in ${dashboard_npm_dir}"
  VERBATIM)

# ECharts with only the parts the pages use, one minified classic script (global echarts). The
# entry is copied next to node_modules so that esbuild resolves 'echarts/core' there. esbuild runs
# without its install script: its JS entry finds the native binary in @esbuild/<platform>, which
# npm installed as an optional dependency.
set(echarts_entry ${CMAKE_CURRENT_SOURCE_DIR}/bundles/echarts.js)
set(echarts_bundle ${CMAKE_CURRENT_BINARY_DIR}/bundles/echarts.min.js)
add_custom_command(
  OUTPUT ${echarts_bundle}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${echarts_entry} ${dashboard_npm_dir}/echarts_entry.js
  COMMAND ${CMAKE_COMMAND} -E chdir ${dashboard_npm_dir}
          ${WHEELSET_NODE} node_modules/esbuild/bin/esbuild echarts_entry.js --bundle --minify --format=iife
          --target=es2020 --legal-comments=none --log-level=warning --outfile=${echarts_bundle}
  DEPENDS ${echarts_entry} ${dashboard_npm_stamp}
  COMMENT "Dashboard: bundling ECharts (bundles/echarts.js) with esbuild"
  VERBATIM)

# The site: every file of src/ plus vendor/ (the libraries and their licences); re-assembled
# when a source file (a new one too: CONFIGURE_DEPENDS) or the installed packages change.
file(GLOB_RECURSE dashboard_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
add_custom_command(
  OUTPUT ${dashboard_site_stamp}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/src
          -DNODE_MODULES=${dashboard_npm_dir}/node_modules -DECHARTS_BUNDLE=${echarts_bundle}
          -DSITE_DIR=${dashboard_site_dir}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/assemble_site.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${dashboard_site_stamp}
  DEPENDS ${dashboard_sources} ${dashboard_npm_stamp} ${echarts_bundle} ${CMAKE_CURRENT_SOURCE_DIR}/assemble_site.cmake
  COMMENT "Dashboard: assembling ${dashboard_site_dir}"
  VERBATIM)

add_custom_target(wheelset_dashboard ALL DEPENDS ${dashboard_site_stamp})

# For the server (its default --dashboard-dir in the build tree) and the install rules
# (install(DIRECTORY ${WHEELSET_DASHBOARD_SITE_DIR}/ ...)).
set(WHEELSET_DASHBOARD_SITE_DIR ${dashboard_site_dir} CACHE INTERNAL
    "The assembled dashboard site (static files) in the build tree")
