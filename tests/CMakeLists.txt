# Unit and regression tests (GoogleTest, via CTest) and benchmarks (Google Benchmark).
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

add_library(wheelset_test_support INTERFACE)
target_include_directories(wheelset_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(wheelset_test_support INTERFACE wheelset_solver GTest::gtest_main)

# One executable per tests/unit/test_<module>.cpp, labelled "unit;<module>".
file(GLOB WHEELSET_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(src ${WHEELSET_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE wheelset_test_support)
  gtest_discover_tests(${name} PROPERTIES LABELS "unit;${module}" DISCOVERY_TIMEOUT 60)
endforeach()

# Optimiser tests: tests/optimiser/test_<module>.cpp, labelled "optimiser;<module>".
file(GLOB WHEELSET_OPTIMISER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/optimiser/test_*.cpp)
foreach(src ${WHEELSET_OPTIMISER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${name})
  add_executable(optimiser_${name} ${src})
  target_link_libraries(optimiser_${name} PRIVATE wheelset_test_support wheelset_optimiser)
  gtest_discover_tests(optimiser_${name} PROPERTIES LABELS "optimiser;${module}" DISCOVERY_TIMEOUT 60)
endforeach()

# Server tests: tests/server/test_<module>.cpp against the server's core library (no network),
# labelled "server;<module>".
file(GLOB WHEELSET_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/test_*.cpp)
foreach(src ${WHEELSET_SERVER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" module ${name})
  add_executable(server_${name} ${src})
  target_link_libraries(server_${name} PRIVATE wheelset_test_support wheelset_server_core)
  # Their jobs run in the workers of the build (JobManagerOptions::worker_dir).
  add_dependencies(server_${name} wheelset-job-worker wheelset-optimise-worker)
  # ENVIRONMENT before LABELS: the discovered tests' properties are a flat list, and the labels'
  # list would swallow what follows it.
  gtest_discover_tests(server_${name} DISCOVERY_TIMEOUT 60 PROPERTIES
                       ENVIRONMENT "WHEELSET_WORKER_DIR=$<TARGET_FILE_DIR:wheelset-job-worker>" LABELS "server;${module}")
endforeach()

# Benchmarks: built with the tests, run by hand (see README, Performance).
file(GLOB WHEELSET_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/bench_*.cpp)
foreach(src ${WHEELSET_BENCHMARKS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/allocator_setup.cpp)
  target_link_libraries(${name} PRIVATE wheelset_solver wheelset_optimiser benchmark::benchmark_main)
endforeach()
# The work-budget estimator against measurement (a benchmark program with its own main).
add_executable(work_estimate_check ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/work_estimate_check.cpp)
target_link_libraries(work_estimate_check PRIVATE wheelset_solver wheelset_optimiser)

# End-to-end: the command-line program on the embedded reference set.
add_test(NAME e2e.cli_smoke COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_smoke.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_smoke PROPERTIES LABELS "e2e" TIMEOUT 300)
add_test(NAME e2e.cli_help COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_help.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_help PROPERTIES LABELS "e2e" TIMEOUT 120)
add_test(NAME e2e.cli_optimise COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_optimise.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_optimise PROPERTIES LABELS "e2e" TIMEOUT 600)
add_test(NAME e2e.mpi_study COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/mpi_study.py
         $<TARGET_FILE:wheelset> $<TARGET_FILE:wheelset-mpi-study> $<TARGET_FILE:wheelset-server>)
set_tests_properties(e2e.mpi_study PROPERTIES LABELS "e2e;mpi" TIMEOUT 600)
add_test(NAME e2e.cli_validity COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_validity.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_validity PROPERTIES LABELS "e2e" TIMEOUT 300)
add_test(NAME e2e.cli_identify COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_identify.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_identify PROPERTIES LABELS "e2e" TIMEOUT 120)
add_test(NAME e2e.cli_calibrate COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_calibrate.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.cli_calibrate PROPERTIES LABELS "e2e" TIMEOUT 120)

# End-to-end: the gRPC server with a fresh store, through the generated Python stubs.
add_test(NAME e2e.server_smoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/server_smoke.py $<TARGET_FILE:wheelset-server>
                 ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.server_smoke PROPERTIES LABELS "e2e;server" TIMEOUT 120)
# The store end to end: results over the message limit, DeleteJob, one server per store, a full store.
add_test(NAME e2e.server_store
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/server_store.py $<TARGET_FILE:wheelset-server>
                 $<TARGET_FILE:wheelset> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.server_store PROPERTIES LABELS "e2e;server" TIMEOUT 120)
# Work budgets and cancellation end to end: refusals, deadlines, CancelJob, SIGTERM, watch caps.
add_test(NAME e2e.server_limits
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/server_limits.py $<TARGET_FILE:wheelset-server>
                 $<TARGET_FILE:wheelset> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.server_limits PROPERTIES LABELS "e2e;server" TIMEOUT 120)
# Jobs in worker processes: Ipopt and Ceres apart (ldd), two optimisations at once, a cancelled
# study's rows, a crashed and an over-memory worker (test hooks), no worker left after SIGKILL.
add_test(NAME e2e.server_workers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/server_workers.py $<TARGET_FILE:wheelset-server>
                 ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.server_workers PROPERTIES LABELS "e2e;server" TIMEOUT 180)
# Users and roles over a real socket: each role against each RPC, job owners, cancelling others'
# jobs, revoked and missing tokens, `wheelset-server users`, the CLI's --token-file.
add_test(NAME e2e.roles
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/roles.py $<TARGET_FILE:wheelset-server>
                 $<TARGET_FILE:wheelset> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.roles PROPERTIES LABELS "e2e;server" TIMEOUT 90)
# The program's --server route against its local run: the same JSON and CSV.
add_test(NAME e2e.cli_remote
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_remote.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server>)
set_tests_properties(e2e.cli_remote PROPERTIES LABELS "e2e;server" TIMEOUT 300)
# TLS with certificates made by openssl in the test: server-only TLS (CLI and Python), mutual TLS
# from a --config file, wrong CA, expired and misnamed certificates, plaintext refused; the start-up
# refusals (beyond loopback without TLS, bad files, a bad config line); the certificate reloaded.
add_test(NAME e2e.tls_server
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/tls_server.py $<TARGET_FILE:wheelset-server>
                 $<TARGET_FILE:wheelset> ${WHEELSET_PROTO_PYTHON_DIR})
add_test(NAME e2e.tls_reload
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/tls_reload.py $<TARGET_FILE:wheelset-server>
                 ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.tls_server e2e.tls_reload PROPERTIES LABELS "e2e;server;tls" TIMEOUT 90)
# --version of every program, `wheelset outputs`, and jobs printed as their commands print them
# (job get/watch/rerun/list) against a server on loopback.
add_test(NAME e2e.cli_jobs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_jobs.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> $<TARGET_FILE:wheelset-job-worker> $<TARGET_FILE:wheelset-optimise-worker>
                 $<TARGET_FILE:wheelset-mpi-study> ${PROJECT_SOURCE_DIR} ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.cli_jobs PROPERTIES LABELS "e2e;server" TIMEOUT 180)
# No installed program links both Ipopt and SuiteSparse (Ceres), and each is on its side (ldd, nm);
# no other executable of the build tree outside tests/ links both either.
set(WHEELSET_INSTALLED_PROGRAM_ARGS)
foreach(program wheelset wheelset-optimise wheelset-server wheelset-job-worker wheelset-optimise-worker wheelset-mpi-study)
  list(APPEND WHEELSET_INSTALLED_PROGRAM_ARGS ${program}=$<TARGET_FILE:${program}>)
endforeach()
add_test(NAME e2e.executable_libraries
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/executable_libraries.py ${CMAKE_BINARY_DIR}
                 ${WHEELSET_INSTALLED_PROGRAM_ARGS})
set_tests_properties(e2e.executable_libraries PROPERTIES LABELS "e2e;licence" TIMEOUT 60)
# `wheelset --version` and `wheelset-server --version`: the same version, git revision and model.
add_test(NAME e2e.version_match
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/version_match.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> $<TARGET_FILE:wheelset-optimise>)
set_tests_properties(e2e.version_match PROPERTIES LABELS "e2e;version" TIMEOUT 60)
# The model hash follows the sources (a small tree, one byte changed) and the build's is the one
# `wheelset --version` names.
add_test(NAME e2e.model_hash
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/model_hash.py ${CMAKE_COMMAND}
                 ${PROJECT_SOURCE_DIR}/solver/model_hash.cmake ${CMAKE_BINARY_DIR}/solver/model_hash.cpp $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.model_hash PROPERTIES LABELS "e2e;version" TIMEOUT 60)
# The users'-CI one-liner (scripts/ci_smoke.sh): pass and fail on a traction-RMS limit.
add_test(NAME e2e.ci_smoke COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/ci_smoke.py ${CMAKE_BINARY_DIR})
set_tests_properties(e2e.ci_smoke PROPERTIES LABELS "e2e;server" TIMEOUT 240)
# The Python client (clients/python) and every plot of wheelset_plots.py against a local server.
add_test(NAME e2e.python_client
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/python_client.py $<TARGET_FILE:wheelset-server>
                 ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.python_client PROPERTIES LABELS "e2e" TIMEOUT 180 ENVIRONMENT "MPLBACKEND=Agg")
# The main job's plots (clients/python/main_job_plots.py) against the CSV files beside them.
add_test(NAME e2e.main_job_plots
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/main_job_plot_data.py $<TARGET_FILE:wheelset>)
set_tests_properties(e2e.main_job_plots PROPERTIES LABELS "e2e" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")

# `wheelset compare`: the same comparison locally and with --server (byte-identical JSON, text and
# CSV), n/a outputs, bad input and the exit codes, against a server on loopback.
add_test(NAME e2e.cli_compare
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_compare.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server>)
set_tests_properties(e2e.cli_compare PROPERTIES LABELS "e2e;server" TIMEOUT 120)
add_test(NAME e2e.cli_pareto
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_pareto.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server>)
set_tests_properties(e2e.cli_pareto PROPERTIES LABELS "e2e;server" TIMEOUT 300)
# `wheelset motor`: the torque-speed family locally and with --server (byte-identical JSON, text and
# CSV), bad --supply-frequency, the report limit, and wheelset_plots.py motor's PNG.
add_test(NAME e2e.cli_motor
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_motor.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.cli_motor PROPERTIES LABELS "e2e;server" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
# `wheelset campbell`: the Campbell diagram locally and with --server (byte-identical JSON, text and
# CSVs, the Campbell RPC), bad --speeds and --speed, and wheelset_plots.py campbell's PNG.
add_test(NAME e2e.cli_campbell
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_campbell.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.cli_campbell PROPERTIES LABELS "e2e;server" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
# `wheelset start-up`: a short start-up locally and as a server job (byte-identical JSON, text and
# CSVs), wheel spin without anti-slip, bad options, a cancelled job, and wheelset_plots.py start-up's PNGs.
add_test(NAME e2e.cli_start_up
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_start_up.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> ${WHEELSET_PROTO_PYTHON_DIR})
# Install and package (server/packaging): `cmake --install` into a temporary prefix and the installed
# programs run from there (a server finding its workers in libexec/wheelset); the .deb built once
# (fixture wheelset_deb) and checked (dpkg-deb --info/--contents, systemd-analyze, lintian); the .deb
# installed with dpkg on this machine (root), its server run by hand, removed and purged. Exit 77:
# skipped, naming the missing tool or why the machine is not one to install on.
set(WHEELSET_PACKAGE_TEST_DIR ${CMAKE_BINARY_DIR}/package_test)
add_test(NAME package.install_prefix
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/installed_prefix.py ${CMAKE_BINARY_DIR})
add_test(NAME package.deb_build
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/installed_package.py build ${CMAKE_BINARY_DIR}
                 ${WHEELSET_PACKAGE_TEST_DIR})
add_test(NAME package.deb_fields
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/installed_package.py fields ${WHEELSET_PACKAGE_TEST_DIR})
add_test(NAME package.dpkg_install
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/installed_package.py dpkg ${WHEELSET_PACKAGE_TEST_DIR})
set_tests_properties(package.install_prefix package.deb_build package.deb_fields package.dpkg_install PROPERTIES
                     LABELS "package" TIMEOUT 240 SKIP_RETURN_CODE 77)
# Both run the install rules, which write the build's install_manifest.txt.
set_tests_properties(package.install_prefix package.deb_build PROPERTIES RESOURCE_LOCK wheelset_install)
set_tests_properties(package.deb_build PROPERTIES FIXTURES_SETUP wheelset_deb)
set_tests_properties(package.deb_fields package.dpkg_install PROPERTIES FIXTURES_REQUIRED wheelset_deb)
# dpkg changes the machine (/usr, /etc): alone.
set_tests_properties(package.dpkg_install PROPERTIES RUN_SERIAL ON)

set_tests_properties(e2e.cli_start_up PROPERTIES LABELS "e2e;server" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")
# `wheelset bifurcation`: the Hopf point and its cycles by continuation locally and as a server job
# (byte-identical JSON, text and CSVs), hopf --method continuation, bad options, the plots.
add_test(NAME e2e.cli_bifurcation
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/cli_bifurcation.py $<TARGET_FILE:wheelset>
                 $<TARGET_FILE:wheelset-server> ${WHEELSET_PROTO_PYTHON_DIR})
set_tests_properties(e2e.cli_bifurcation PROPERTIES LABELS "e2e;server" TIMEOUT 120 ENVIRONMENT "MPLBACKEND=Agg")

# The dashboard's JSON API and static files (wheelset-server --http, issue 20) over a real socket:
# every route and its error codes, Server-Sent Events and their resume, the study table against
# the CSV of `wheelset job get`, /api/rpc/Evaluate against gRPC, users over HTTPS, the guards
# (Host, Origin, Content-Type, body size), static files, the security headers.
add_test(NAME e2e.http_api
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/http_api.py $<TARGET_FILE:wheelset-server>
                 $<TARGET_FILE:wheelset> ${WHEELSET_PROTO_PYTHON_DIR} ${CMAKE_BINARY_DIR}/clients/dashboard/site)
set_tests_properties(e2e.http_api PROPERTIES LABELS "e2e;server;http" TIMEOUT 120)

# The dashboard in a real browser (tests/browser): playwright-core from the committed lock, installed
# by `npm ci` in the build tree (never node_modules in the source tree), driving Debian's chromium
# against a server with --http; screenshots into tests/screenshots of the build tree.
find_program(WHEELSET_NODE node REQUIRED)
find_program(WHEELSET_NPM npm REQUIRED)  # as clients/dashboard finds it
set(browser_src ${CMAKE_CURRENT_SOURCE_DIR}/browser)
set(browser_dir ${CMAKE_CURRENT_BINARY_DIR}/browser)
set(browser_stamp ${browser_dir}/npm-ci.stamp)
add_custom_command(
  OUTPUT ${browser_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${browser_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${browser_src}/package.json ${browser_src}/package-lock.json ${browser_dir}/
  COMMAND ${CMAKE_COMMAND} -E chdir ${browser_dir} ${WHEELSET_NPM} ci --ignore-scripts --no-audit --no-fund
  COMMAND ${CMAKE_COMMAND} -E touch ${browser_stamp}
  DEPENDS ${browser_src}/package.json ${browser_src}/package-lock.json
  COMMENT "Browser tests: npm ci (playwright-core) in ${browser_dir}"
  VERBATIM)
add_custom_target(wheelset_browser_tests ALL DEPENDS ${browser_stamp})
add_test(NAME browser.dashboard COMMAND ${WHEELSET_NODE} --test ${browser_src}/dashboard.test.mjs)
set_tests_properties(browser.dashboard PROPERTIES LABELS "e2e;browser" TIMEOUT 300 ENVIRONMENT
  "WHEELSET_SERVER=$<TARGET_FILE:wheelset-server>;WHEELSET_CLI=$<TARGET_FILE:wheelset>;WHEELSET_DASHBOARD_SITE=${CMAKE_BINARY_DIR}/clients/dashboard/site;WHEELSET_SCREENSHOT_DIR=${CMAKE_CURRENT_BINARY_DIR}/screenshots;WHEELSET_BROWSER_NODE_DIR=${browser_dir}")

# The dashboard's page-free modules (formatting, units, the JSON reviver, the event-stream parser,
# filters, decimation, plot options) under Node's test runner: no browser, no npm packages.
add_test(NAME dashboard.front_end COMMAND ${WHEELSET_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/front_end.test.mjs)
set_tests_properties(dashboard.front_end PROPERTIES LABELS "unit;dashboard" TIMEOUT 60)

# Regression: the figures the README quotes against their baselines (tests/regression).
add_test(NAME regression.readme_figures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/check_figures.py $<TARGET_FILE:wheelset>)
set_tests_properties(regression.readme_figures PROPERTIES LABELS "regression" TIMEOUT 600)

# AUTO-07p (Debian's auto-07p) as an independent check of the continuation library: AUTO's
# objects linked with our equations file (tests/support/auto07p/drive.c) and the drive model's
# right-hand side behind a C shim; run_auto_drive.py continues the reference regime's equilibria
# and its cycles in zeta_a and writes the cycle branch to the build tree (AUTO's own error, NTST
# 200 against 100, below 1e-5). Only when the package is installed (scripts/install_deps.sh
# installs it) and gfortran links its objects.
set(WHEELSET_AUTO07P_DIR /usr/lib/auto-07p CACHE PATH "AUTO-07p's directory (lib/*.o, libauto_c.a)")
find_path(WHEELSET_AUTO07P_INCLUDE_DIR auto_f2c.h)
find_program(WHEELSET_GFORTRAN gfortran)
if(WHEELSET_AUTO07P_INCLUDE_DIR AND WHEELSET_GFORTRAN AND EXISTS ${WHEELSET_AUTO07P_DIR}/lib/libauto_c.a)
  enable_language(C)
  execute_process(COMMAND ${WHEELSET_GFORTRAN} -print-file-name=libgfortran.so
                  OUTPUT_VARIABLE WHEELSET_LIBGFORTRAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  # AUTO's library objects, as cmds.make links them ($(AUTO_DIR)/lib/*.o -lauto_c).
  file(GLOB WHEELSET_AUTO07P_OBJECTS ${WHEELSET_AUTO07P_DIR}/lib/*.o)
  set(auto_support ${CMAKE_CURRENT_SOURCE_DIR}/support/auto07p)
  add_library(wheelset_auto07p_shim STATIC ${auto_support}/drive_rhs_shim.cpp)
  target_include_directories(wheelset_auto07p_shim PUBLIC ${auto_support})
  target_link_libraries(wheelset_auto07p_shim PUBLIC wheelset_solver)
  add_executable(wheelset_auto_drive ${auto_support}/drive.c ${WHEELSET_AUTO07P_OBJECTS})
  target_include_directories(wheelset_auto_drive SYSTEM PRIVATE ${WHEELSET_AUTO07P_INCLUDE_DIR})
  # AUTO's interface passes every user function arguments it does not use.
  set_source_files_properties(${auto_support}/drive.c PROPERTIES COMPILE_OPTIONS -Wno-unused-parameter)
  # AUTO's objects are built with -fopenmp (libgomp) and need the Fortran runtime.
  target_link_libraries(wheelset_auto_drive PRIVATE wheelset_auto07p_shim ${WHEELSET_AUTO07P_DIR}/lib/libauto_c.a
                        ${WHEELSET_LIBGFORTRAN} -fopenmp)
  set_target_properties(wheelset_auto_drive PROPERTIES LINKER_LANGUAGE CXX)
  add_executable(wheelset_auto_drive_info ${auto_support}/drive_case_info.cpp)
  target_link_libraries(wheelset_auto_drive_info PRIVATE wheelset_auto07p_shim)
  add_test(NAME auto07p.drive_cycles
           COMMAND /usr/bin/python3 ${auto_support}/run_auto_drive.py --auto-exe $<TARGET_FILE:wheelset_auto_drive>
                   --info-exe $<TARGET_FILE:wheelset_auto_drive_info> --auto-dir ${WHEELSET_AUTO07P_DIR}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/auto07p/drive_cycles.csv --mesh-check --max-mesh-difference 1e-5)
  set_tests_properties(auto07p.drive_cycles PROPERTIES LABELS "auto07p" TIMEOUT 600 FIXTURES_SETUP auto07p_drive_cycles)
  # Our zeta_a cycle branch against AUTO's CSV: the Hopf point, period and traction amplitude at its user points.
  add_executable(wheelset_compare_drive_cycles ${auto_support}/compare_drive_cycles.cpp)
  target_link_libraries(wheelset_compare_drive_cycles PRIVATE wheelset_solver)
  add_test(NAME auto07p.compare_drive_cycles
           COMMAND $<TARGET_FILE:wheelset_compare_drive_cycles> ${CMAKE_CURRENT_BINARY_DIR}/auto07p/drive_cycles.csv)
  set_tests_properties(auto07p.compare_drive_cycles PROPERTIES LABELS "auto07p" TIMEOUT 300
                       FIXTURES_REQUIRED auto07p_drive_cycles)
  # The subcritical guidance Hopf point at kappa 5: AUTO's cycles from it in zeta_y (PAR(2)) up to
  # their fold (STOP LP1), then our fold of cycles against AUTO's (zeta_y, period, traction amplitude).
  add_test(NAME auto07p.cycle_fold
           COMMAND /usr/bin/python3 ${auto_support}/run_auto_drive.py --auto-exe $<TARGET_FILE:wheelset_auto_drive>
                   --info-exe $<TARGET_FILE:wheelset_auto_drive_info> --auto-dir ${WHEELSET_AUTO07P_DIR}
                   --kappa 5 --parameter zeta_y --start 0.05 --stop LP1 --epss 1e-10
                   --out ${CMAKE_CURRENT_BINARY_DIR}/auto07p/cycle_fold.csv --mesh-check --max-mesh-difference 1e-5)
  set_tests_properties(auto07p.cycle_fold PROPERTIES LABELS "auto07p" TIMEOUT 600 FIXTURES_SETUP auto07p_cycle_fold)
  add_executable(wheelset_compare_cycle_fold ${auto_support}/compare_cycle_fold.cpp)
  target_link_libraries(wheelset_compare_cycle_fold PRIVATE wheelset_solver)
  add_test(NAME auto07p.compare_cycle_fold
           COMMAND $<TARGET_FILE:wheelset_compare_cycle_fold> ${CMAKE_CURRENT_BINARY_DIR}/auto07p/cycle_fold.csv)
  set_tests_properties(auto07p.compare_cycle_fold PROPERTIES LABELS "auto07p" TIMEOUT 300
                       FIXTURES_REQUIRED auto07p_cycle_fold)
  # The undamped drive at mu_s 0.25 (kappa 2): its two coexisting stable cycles at zero damping,
  # the torsion cycle from its Hopf point in zeta_t and the rebound cycle from its one in zeta_y.
  foreach(parameter zeta_t zeta_y)
    add_test(NAME auto07p.undamped_cycles_${parameter}
             COMMAND /usr/bin/python3 ${auto_support}/run_auto_drive.py --auto-exe $<TARGET_FILE:wheelset_auto_drive>
                     --info-exe $<TARGET_FILE:wheelset_auto_drive_info> --auto-dir ${WHEELSET_AUTO07P_DIR}
                     --case undamped --parameter ${parameter}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/auto07p/undamped_cycles_${parameter}.csv)
    set_tests_properties(auto07p.undamped_cycles_${parameter} PROPERTIES LABELS "auto07p" TIMEOUT 600)
  endforeach()
else()
  message(STATUS "AUTO-07p not found (auto-07p, gfortran): the auto07p.drive_cycles check is not built")
endif()
