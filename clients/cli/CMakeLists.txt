add_executable(wheelset
  main.cpp
  args.cpp
  common.cpp
  command_params.cpp
  command_modes.cpp
  command_receptance.cpp)
target_link_libraries(wheelset PRIVATE wheelset_solver nlohmann_json::nlohmann_json)
