add_executable(wheelset
  main.cpp
  args.cpp
  common.cpp
  option_names.cpp
  case_options.cpp
  command_params.cpp
  command_modes.cpp
  command_receptance.cpp
  vertical_common.cpp
  command_track.cpp
  command_frf.cpp
  command_spectra.cpp
  drive_common.cpp
  command_drive.cpp
  command_forced.cpp)
target_link_libraries(wheelset PRIVATE wheelset_solver nlohmann_json::nlohmann_json)
