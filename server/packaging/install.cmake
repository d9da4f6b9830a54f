# Installation (`cmake --install`, GNUInstallDirs) and the Debian package (CPack DEB,
# scripts/package.sh -> build/wheelset_<version>_<arch>.deb). Included from the top-level
# CMakeLists.txt after the programs' directories (it names their targets). Layout under the prefix:
#   bin/                       wheelset, wheelset-server, wheelset-mpi-study
#   libexec/wheelset/          the job workers and wheelset-optimise (found from bin/ by a relative
#                              path, so any prefix works)
#   lib/python3/dist-packages/ wheelset_client (+ its generated stubs in wheelset_client/_generated)
#   share/wheelset/            data/ (the reference set's CSV files), python/ (the plot scripts),
#                              dashboard/ (the pages wheelset-server --http serves)
#   share/doc/wheelset/        README, CHANGELOG, LICENSE, NOTICE, third_party/, server/, python/
#   share/man/man1/            the programs' man pages (help2man, at build time)
#   etc/wheelset/server.conf, lib/systemd/system/wheelset-server.service: /etc/... and
#                              /lib/systemd/system/... when the prefix is /usr (the package)
include(GNUInstallDirs)
# Installing (and CPack, which installs into its staging tree) does not build `all` first:
# scripts/package.sh builds, and the package test packages the build it is part of instead of
# starting a build inside the test run.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(WHEELSET_PACKAGING_DIR ${CMAKE_CURRENT_LIST_DIR})
# Not CMAKE_INSTALL_DOCDIR: that is share/doc/<project name>, and the package is `wheelset`.
set(WHEELSET_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/wheelset)
set(WHEELSET_INSTALL_DATADIR ${CMAKE_INSTALL_DATAROOTDIR}/wheelset)
# Debian's directory for Python 3 modules of every interpreter version.
set(WHEELSET_INSTALL_PYTHONDIR lib/python3/dist-packages CACHE STRING "where the Python client is installed")

# The server finds its workers from bin/ (worker_process.cpp defaultWorkerDir).
file(RELATIVE_PATH WHEELSET_SERVER_BIN_TO_LIBEXEC ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR})
target_compile_definitions(wheelset_server_core PRIVATE WHEELSET_BIN_TO_LIBEXEC="${WHEELSET_SERVER_BIN_TO_LIBEXEC}")

# Programs.
install(TARGETS wheelset wheelset-server wheelset-mpi-study RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(WHEELSET_HELPER_PROGRAMS wheelset-job-worker wheelset-optimise-worker)
if(TARGET wheelset-optimise)
  list(APPEND WHEELSET_HELPER_PROGRAMS wheelset-optimise)
endif()
install(TARGETS ${WHEELSET_HELPER_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/wheelset)
# Full RELRO (Debian's hardening flags; lintian: hardening-no-bindnow): the dynamic symbols bound at
# start and the GOT read-only after it. Only the link changes.
foreach(program wheelset wheelset-server wheelset-mpi-study ${WHEELSET_HELPER_PROGRAMS})
  target_link_options(${program} PRIVATE -Wl,-z,relro -Wl,-z,now)
endforeach()
# The health probe of the container's HEALTHCHECK and the package test (Python, installed client).
# Configured with the project's version (its --version).
configure_file(${WHEELSET_PACKAGING_DIR}/wheelset-health-probe ${PROJECT_BINARY_DIR}/packaging/wheelset-health-probe @ONLY)
install(PROGRAMS ${PROJECT_BINARY_DIR}/packaging/wheelset-health-probe DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/wheelset)

# The Python client, its generated stubs inside it (wheelset_client/_stubs.py looks there first),
# so that the package adds no top-level `wheelset` or `grpc_health` module to dist-packages.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/clients/python/wheelset_client DESTINATION ${WHEELSET_INSTALL_PYTHONDIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${WHEELSET_PROTO_PYTHON_DIR}/ DESTINATION ${WHEELSET_INSTALL_PYTHONDIR}/wheelset_client/_generated
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
# The plot scripts: run as `python3 /usr/share/wheelset/python/wheelset_plots.py` (not on PATH:
# they are front-ends of the Python client, which is the installed interface).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/clients/python/wheelset_plots.py DESTINATION ${WHEELSET_INSTALL_DATADIR}/python)
install(FILES ${PROJECT_SOURCE_DIR}/clients/python/main_job_plots.py DESTINATION ${WHEELSET_INSTALL_DATADIR}/python)

# Data: the reference set and the measured inputs beside it (also embedded in the programs).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/solver/data/ DESTINATION ${WHEELSET_INSTALL_DATADIR}/data)
# The dashboard's static site (clients/dashboard: the pages and the vendored uPlot and ECharts with
# their licences), which wheelset-server --http finds at bin/../share/wheelset/dashboard.
install(DIRECTORY ${WHEELSET_DASHBOARD_SITE_DIR}/ DESTINATION ${WHEELSET_INSTALL_DATADIR}/dashboard)

# Documentation and licences. LICENSE, NOTICE and the third-party texts (target wheelset_licences)
# are optional only while they do not exist yet in a checkout; the package test requires them.
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${WHEELSET_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/NOTICE DESTINATION ${WHEELSET_INSTALL_DOCDIR} OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/server/README.md DESTINATION ${WHEELSET_INSTALL_DOCDIR}/server)
install(FILES ${PROJECT_SOURCE_DIR}/clients/python/README.md DESTINATION ${WHEELSET_INSTALL_DOCDIR}/python)
install(FILES ${WHEELSET_PACKAGING_DIR}/debian/copyright DESTINATION ${WHEELSET_INSTALL_DOCDIR})
# A native package's changelog.gz in Debian's format (lintian: no-changelog): one entry for this
# version pointing at CHANGELOG.md. Its date, and the man pages', is SOURCE_DATE_EPOCH when set,
# else the last commit's (reproducible builds), else now.
set(WHEELSET_DEBIAN_CHANGELOG ${PROJECT_BINARY_DIR}/packaging/changelog)
if(DEFINED ENV{SOURCE_DATE_EPOCH})
  set(WHEELSET_SOURCE_DATE_EPOCH $ENV{SOURCE_DATE_EPOCH})
else()
  execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} log -1 --format=%ct OUTPUT_VARIABLE WHEELSET_SOURCE_DATE_EPOCH
                  RESULT_VARIABLE rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT WHEELSET_SOURCE_DATE_EPOCH MATCHES "^[0-9]+$")
    string(TIMESTAMP WHEELSET_SOURCE_DATE_EPOCH "%s" UTC)
  endif()
  set(ENV{SOURCE_DATE_EPOCH} ${WHEELSET_SOURCE_DATE_EPOCH})  # for string(TIMESTAMP) below
endif()
string(TIMESTAMP WHEELSET_CHANGELOG_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
set(WHEELSET_MAINTAINER "wheelset maintainers <maintainers@users.noreply.wheelset.example>"
    CACHE STRING "the package's Maintainer field and its changelog's signature")
file(CONFIGURE OUTPUT ${WHEELSET_DEBIAN_CHANGELOG} CONTENT
"wheelset (${PROJECT_VERSION}) unstable; urgency=medium

  * Release ${PROJECT_VERSION}: see /usr/share/doc/wheelset/CHANGELOG.md.

 -- ${WHEELSET_MAINTAINER}  ${WHEELSET_CHANGELOG_DATE}
")
add_custom_command(OUTPUT ${WHEELSET_DEBIAN_CHANGELOG}.gz
  COMMAND gzip -9nkf ${WHEELSET_DEBIAN_CHANGELOG}
  DEPENDS ${WHEELSET_DEBIAN_CHANGELOG}
  COMMENT "Debian changelog (gzip -9n)")
add_custom_target(wheelset_debian_changelog ALL DEPENDS ${WHEELSET_DEBIAN_CHANGELOG}.gz)
install(FILES ${WHEELSET_DEBIAN_CHANGELOG}.gz DESTINATION ${WHEELSET_INSTALL_DOCDIR})
if(TARGET wheelset_licences)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/licenses/third_party/ DESTINATION ${WHEELSET_INSTALL_DOCDIR}/third_party)
else()
  install(DIRECTORY ${PROJECT_BINARY_DIR}/licenses/third_party/ DESTINATION ${WHEELSET_INSTALL_DOCDIR}/third_party OPTIONAL)
endif()
install(FILES ${WHEELSET_PACKAGING_DIR}/lintian-overrides DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/lintian/overrides
        RENAME wheelset)

# Man pages: help2man from each program's --help and --version, at build time into the build
# tree (never committed).
set(WHEELSET_MAN_DIR ${PROJECT_BINARY_DIR}/man)
find_program(WHEELSET_HELP2MAN help2man)
set(WHEELSET_MAN_PAGES)
if(WHEELSET_HELP2MAN)
  foreach(entry "wheelset|design analyses and optimisation of a railway traction drive"
                "wheelset-server|the wheelset gRPC service with its job store"
                "wheelset-mpi-study|a wheelset design study split over MPI ranks")
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 program)
    list(GET entry 1 summary)
    set(page ${WHEELSET_MAN_DIR}/${program}.1.gz)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${WHEELSET_MAN_DIR}
      COMMAND ${CMAKE_COMMAND} -E env SOURCE_DATE_EPOCH=${WHEELSET_SOURCE_DATE_EPOCH}
              ${CMAKE_COMMAND} -DHELP2MAN=${WHEELSET_HELP2MAN} -DPROGRAM=$<TARGET_FILE:${program}>
              "-DSUMMARY=${summary}" -DOUT=${page} -P ${WHEELSET_PACKAGING_DIR}/make_man_page.cmake
      DEPENDS ${program} ${WHEELSET_PACKAGING_DIR}/make_man_page.cmake
      COMMENT "Man page of ${program} (help2man)")
    list(APPEND WHEELSET_MAN_PAGES ${page})
  endforeach()
  add_custom_target(wheelset_man_pages ALL DEPENDS ${WHEELSET_MAN_PAGES})
  install(FILES ${WHEELSET_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found (scripts/install_deps.sh installs it): no man pages are installed")
endif()

# The system files: /etc and /lib/systemd/system for the prefix /usr (the package, as
# GNUInstallDirs puts sysconfdir there), else under the prefix, so that a trial install into a
# temporary prefix writes nothing outside it. Decided at install time: `--prefix` may differ
# from the configured one.
install(CODE "
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(wheelset_sysconf /etc)
    set(wheelset_unitdir /lib/systemd/system)
  else()
    set(wheelset_sysconf \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}\")
    set(wheelset_unitdir \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
  endif()
  file(INSTALL DESTINATION \"\${wheelset_sysconf}/wheelset\" TYPE FILE FILES \"${WHEELSET_PACKAGING_DIR}/server.conf\")
  file(INSTALL DESTINATION \"\${wheelset_unitdir}\" TYPE FILE FILES \"${WHEELSET_PACKAGING_DIR}/wheelset-server.service\")
")

include(${WHEELSET_PACKAGING_DIR}/package.cmake)
