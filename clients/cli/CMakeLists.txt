# The option parsing and the case / study front-end pieces, shared by the `wheelset` program and
# the MPI study program (clients/mpi): no Ceres or Ipopt in it.
add_library(wheelset_cli_common STATIC
  args.cpp
  common.cpp
  option_names.cpp
  local_budget.cpp
  case_options.cpp
  design_options.cpp
  study_options.cpp
  progress_line.cpp)
target_include_directories(wheelset_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wheelset_cli_common PUBLIC wheelset_evaluation nlohmann_json::nlohmann_json)

# The client of wheelset-server (--server): gRPC and the message conversions.
add_library(wheelset_cli_remote STATIC remote_client.cpp)
target_include_directories(wheelset_cli_remote PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wheelset_cli_remote PUBLIC wheelset_proto_convert)
# TLS towards the server (--tls-ca, --tls-cert/--tls-key, --tls-server-name).
target_sources(wheelset_cli_remote PRIVATE remote_tls.cpp)

# What both `wheelset` and `wheelset-optimise` run: the exit codes of a command, `job start`, the
# job's JSON, the design problem as a server request, the Pareto front's output.
add_library(wheelset_cli_frontend STATIC command_runner.cpp job_start.cpp job_json.cpp remote_design.cpp pareto_output.cpp)
target_include_directories(wheelset_cli_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wheelset_cli_frontend PUBLIC wheelset_cli_common wheelset_cli_remote)

# No executable links both Ipopt (CPL/EPL, GPL-incompatible) and Debian's Ceres, which links the
# GPL-2+ parts of SuiteSparse (CHOLMOD): `wheelset` keeps Ceres (identify, calibrate) and runs
# optimise and pareto (Ipopt) in wheelset-optimise with the same arguments (design_forward.cpp).
# Both link wheelset_optimiser, a static library: only the objects a program references reach it,
# and --as-needed drops the shared libraries it does not call; tests/e2e/executable_libraries.py
# checks every executable with ldd.
add_executable(wheelset-optimise optimise_main.cpp command_optimise.cpp command_pareto.cpp)
target_link_libraries(wheelset-optimise PRIVATE wheelset_cli_frontend wheelset_optimiser)

# wheelset-optimise is found next to `wheelset` (the build tree), else installed under
# <libexecdir>/wheelset: the path from bindir to libexecdir, relative so that a relocated prefix works.
include(GNUInstallDirs)
file(RELATIVE_PATH WHEELSET_BIN_TO_LIBEXEC ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR})
set_source_files_properties(helper_program.cpp PROPERTIES COMPILE_DEFINITIONS WHEELSET_BIN_TO_LIBEXEC="${WHEELSET_BIN_TO_LIBEXEC}")

add_executable(wheelset
  main.cpp
  design_forward.cpp
  helper_program.cpp
  analysis_command.cpp
  command_params.cpp
  command_modes.cpp
  command_receptance.cpp
  vertical_common.cpp
  command_track.cpp
  command_spectra.cpp
  drive_common.cpp
  command_drive.cpp
  command_forced.cpp
  command_motor.cpp
  converter_common.cpp
  command_campbell.cpp
  command_start_up.cpp
  command_bifurcation.cpp
  command_job.cpp
  command_study.cpp
  command_compare.cpp
  command_help.cpp
  command_identify.cpp
  identification_output.cpp
  command_calibrate.cpp
  command_outputs.cpp
  command_server_info.cpp)
# wheelset_request_translate: a job's stored request as the library's problem, to print the job's
# result as its command does (job get|watch).
target_link_libraries(wheelset PRIVATE wheelset_cli_frontend wheelset_optimiser wheelset_request_translate)
add_dependencies(wheelset wheelset-optimise)  # `wheelset optimise` runs it: build them together
foreach(program wheelset wheelset-optimise)
  target_link_options(${program} PRIVATE -Wl,--as-needed)
endforeach()
