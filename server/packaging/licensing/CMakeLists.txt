# The third-party licence texts shipped with the programs (README Licence; NOTICE lists the
# components): at build time, collect_licences.cmake maps every shared library ldd lists for each
# installed program, and the static and header-only libraries built in, to its Debian package and
# copies that package's copyright file into licenses/third_party/ (H2's install rules ship it).
# Nothing here is committed or listed by hand: the texts follow what the programs link.
set(WHEELSET_INSTALLED_PROGRAMS wheelset wheelset-optimise wheelset-server wheelset-job-worker
    wheelset-optimise-worker wheelset-mpi-study)

# What ldd cannot see, found from the packages' own CMake files: Eigen and nlohmann-json
# (header-only) and Ceres (Debian ships a static libceres.a, linked in).
find_package(Ceres 2.1 REQUIRED)
set(WHEELSET_BUILT_IN_FILES)
foreach(target Eigen3::Eigen nlohmann_json::nlohmann_json)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  list(GET dirs 0 dir)
  list(APPEND WHEELSET_BUILT_IN_FILES ${dir})
endforeach()
foreach(property IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_NONE IMPORTED_LOCATION)
  get_target_property(ceres_location Ceres::ceres ${property})
  if(ceres_location)
    list(APPEND WHEELSET_BUILT_IN_FILES ${ceres_location})
    break()
  endif()
endforeach()
if(NOT ceres_location)
  message(FATAL_ERROR "licensing: cannot find Ceres::ceres's library file (its licence text)")
endif()
# A directory is owned by several packages; a file in it names one.
list(TRANSFORM WHEELSET_BUILT_IN_FILES REPLACE "/include/eigen3$" "/include/eigen3/Eigen/Core")
list(TRANSFORM WHEELSET_BUILT_IN_FILES REPLACE "^(.*/include)$" "\\1/nlohmann/json.hpp")
list(JOIN WHEELSET_BUILT_IN_FILES "|" built_in_arg)

set(executables)
foreach(program ${WHEELSET_INSTALLED_PROGRAMS})
  list(APPEND executables $<TARGET_FILE:${program}>)
endforeach()
list(JOIN executables "|" executables_arg)

set(WHEELSET_LICENCES_DIR ${PROJECT_BINARY_DIR}/licenses/third_party)
set(stamp ${CMAKE_CURRENT_BINARY_DIR}/licences.stamp)
add_custom_command(
  OUTPUT ${stamp}
  COMMAND ${CMAKE_COMMAND} "-DEXECUTABLES=${executables_arg}" "-DEXTRA_FILES=${built_in_arg}"
          -DOUTPUT_DIR=${WHEELSET_LICENCES_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/collect_licences.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  DEPENDS ${WHEELSET_INSTALLED_PROGRAMS} ${CMAKE_CURRENT_SOURCE_DIR}/collect_licences.cmake
  COMMENT "Collecting the third-party licence texts into ${WHEELSET_LICENCES_DIR}" VERBATIM)
add_custom_target(wheelset_licences ALL DEPENDS ${stamp})
