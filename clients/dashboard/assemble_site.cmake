# cmake -DSRC_DIR=... -DNODE_MODULES=... -DECHARTS_BUNDLE=... -DSITE_DIR=... -P assemble_site.cmake
# Lays out the dashboard's static site anew: src/ as it is, the vendored library builds in
# vendor/ and each vendored package's licence in vendor/LICENSES/<package>.txt.
foreach(var SRC_DIR NODE_MODULES ECHARTS_BUNDLE SITE_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "assemble_site.cmake: ${var} is not set")
  endif()
endforeach()

# Anew, so that a file removed from src/ leaves the site too.
file(REMOVE_RECURSE ${SITE_DIR})
file(COPY ${SRC_DIR}/ DESTINATION ${SITE_DIR})

# index.html's <!-- modulepreload --> becomes a modulepreload link per module of src/ but app.js
# (which index.html loads itself): the browser fetches the whole module graph at once instead of
# one import level after another (three levels: ~180 ms of a page's start here).
file(GLOB_RECURSE modules RELATIVE ${SRC_DIR} ${SRC_DIR}/*.js)
list(REMOVE_ITEM modules app.js)
list(SORT modules)
set(preload "")
foreach(m IN LISTS modules)
  string(APPEND preload "<link rel=\"modulepreload\" href=\"${m}\">\n  ")
endforeach()
file(READ ${SITE_DIR}/index.html index)
string(FIND "${index}" "<!-- modulepreload -->" marker)
if(marker EQUAL -1)
  message(FATAL_ERROR "assemble_site.cmake: src/index.html has no <!-- modulepreload --> marker")
endif()
string(REPLACE "<!-- modulepreload -->" "${preload}" index "${index}")
file(WRITE ${SITE_DIR}/index.html "${index}")

# The builds the page loads as classic scripts (globals uPlot and echarts) and uPlot's styles.
set(vendored
  ${NODE_MODULES}/uplot/dist/uPlot.iife.min.js
  ${NODE_MODULES}/uplot/dist/uPlot.min.css
  ${ECHARTS_BUNDLE})
foreach(f IN LISTS vendored)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "assemble_site.cmake: ${f} is missing (did npm ci and the ECharts bundle run?)")
  endif()
  file(COPY ${f} DESTINATION ${SITE_DIR}/vendor)
endforeach()

# Licences: our echarts.min.js bundles parts of ECharts, zrender and tslib, so all three go along;
# ECharts' NOTICE and the d3 licence of its bundled code are part of its licence text.
set(licence_packages uplot echarts zrender tslib)
set(licence_files_uplot uplot/LICENSE)
set(licence_files_echarts echarts/LICENSE echarts/NOTICE echarts/licenses/LICENSE-d3)
set(licence_files_zrender zrender/LICENSE)
set(licence_files_tslib tslib/LICENSE.txt)
foreach(package IN LISTS licence_packages)
  set(text "")
  foreach(f IN LISTS licence_files_${package})
    if(NOT EXISTS ${NODE_MODULES}/${f})
      message(FATAL_ERROR "assemble_site.cmake: ${NODE_MODULES}/${f} is missing")
    endif()
    file(READ ${NODE_MODULES}/${f} part)
    if(NOT text STREQUAL "")
      string(APPEND text "\n\n---- ${f} ----\n\n")
    endif()
    string(APPEND text "${part}")
  endforeach()
  file(WRITE ${SITE_DIR}/vendor/LICENSES/${package}.txt "${text}")
endforeach()
