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

add_executable(wheelset
  main.cpp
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
  command_optimise.cpp
  command_pareto.cpp
  remote_design.cpp
  command_job.cpp
  command_study.cpp
  command_compare.cpp
  command_help.cpp
  command_identify.cpp
  identification_output.cpp
  command_calibrate.cpp
  command_outputs.cpp)
# wheelset_request_translate: a job's stored request as the library's problem, to print the job's
# result as its command does (job get|watch).
target_link_libraries(wheelset PRIVATE wheelset_cli_common wheelset_cli_remote wheelset_optimiser wheelset_request_translate)
