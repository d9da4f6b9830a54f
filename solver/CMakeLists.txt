# solver: the physics (MODEL.md). Depends on Eigen only.

# The reference parameter set is embedded in the library at build time (generated, not committed).
set(WHEELSET_REFERENCE_CSV ${CMAKE_CURRENT_SOURCE_DIR}/data/lema_reference.csv)
set(WHEELSET_EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_reference.cpp)
add_custom_command(
  OUTPUT ${WHEELSET_EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${WHEELSET_REFERENCE_CSV} -DOUTPUT=${WHEELSET_EMBEDDED_CPP}
          -DSYMBOL=kEmbeddedReferenceCsv -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${WHEELSET_REFERENCE_CSV} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the reference parameter set")

# The roughness level spectra (MODEL.md §4), embedded the same way.
set(WHEELSET_ROUGHNESS_CSV ${CMAKE_CURRENT_SOURCE_DIR}/data/roughness.csv)
set(WHEELSET_EMBEDDED_ROUGHNESS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_roughness.cpp)
add_custom_command(
  OUTPUT ${WHEELSET_EMBEDDED_ROUGHNESS_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${WHEELSET_ROUGHNESS_CSV} -DOUTPUT=${WHEELSET_EMBEDDED_ROUGHNESS_CPP}
          -DSYMBOL=kEmbeddedRoughnessCsv -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${WHEELSET_ROUGHNESS_CSV} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding the roughness spectra")

# What the build was made from (wheelset/case/version.hpp): the project version and the source's
# git revision, `git describe --always --dirty` ("unknown" without a .git, e.g. from a tarball), in a
# header generated into the build tree (never committed). Evaluated at every build, not only at
# configure time, so that --version follows commits and checkouts; the header is rewritten (and
# version.cpp recompiled) only when the revision changes.
find_package(Git QUIET)
set(WHEELSET_BUILD_INFO_HPP ${CMAKE_CURRENT_BINARY_DIR}/build_info/wheelset_build_info.hpp)
add_custom_target(wheelset_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -DPROJECT_VERSION=${PROJECT_VERSION} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/wheelset_build_info.hpp.in
          -DOUTPUT=${WHEELSET_BUILD_INFO_HPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${WHEELSET_BUILD_INFO_HPP}
  COMMENT "Reading the source's git revision" VERBATIM)

# The model's identity, part of every evaluation-cache key and result (modelVersion()): a SHA-256
# over every file of the model's sources and embedded data (src, include, data: the embedded
# reference set and roughness table) and of how they are built (this file, the embedding script),
# computed at build time by model_hash.cmake into a generated source. It reruns when any of them
# changes; the list's own digest is on its command line so that a removed file reruns it too.
set(WHEELSET_MODEL_ROOTS src include data CMakeLists.txt embed_text.cmake)
set(WHEELSET_MODEL_GLOBS)
foreach(root src include data)
  list(APPEND WHEELSET_MODEL_GLOBS ${CMAKE_CURRENT_SOURCE_DIR}/${root}/*)
endforeach()
file(GLOB_RECURSE WHEELSET_MODEL_FILES CONFIGURE_DEPENDS ${WHEELSET_MODEL_GLOBS})
string(SHA256 WHEELSET_MODEL_LIST_DIGEST "${WHEELSET_MODEL_FILES}")
string(REPLACE ";" "|" WHEELSET_MODEL_ROOTS_ARG "${WHEELSET_MODEL_ROOTS}")
set(WHEELSET_MODEL_HASH_CPP ${CMAKE_CURRENT_BINARY_DIR}/model_hash.cpp)
set(WHEELSET_MODEL_HASH_STAMP ${CMAKE_CURRENT_BINARY_DIR}/model_hash.stamp)
add_custom_command(
  OUTPUT ${WHEELSET_MODEL_HASH_STAMP}
  BYPRODUCTS ${WHEELSET_MODEL_HASH_CPP}
  COMMAND ${CMAKE_COMMAND} -DBASE=${CMAKE_CURRENT_SOURCE_DIR} -DROOTS=${WHEELSET_MODEL_ROOTS_ARG}
          -DOUTPUT=${WHEELSET_MODEL_HASH_CPP} -DLIST_DIGEST=${WHEELSET_MODEL_LIST_DIGEST}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/model_hash.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${WHEELSET_MODEL_HASH_STAMP}
  DEPENDS ${WHEELSET_MODEL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/model_hash.cmake
  COMMENT "Hashing the model's sources and data" VERBATIM)
add_custom_target(wheelset_model_hash DEPENDS ${WHEELSET_MODEL_HASH_STAMP})

# Every solver/src/<family>/*.cpp is part of the library (one file per submodel). The families,
# with the include tree matching (wheelset/<family>/...):
#   numerics    complex and dual numbers, roots, extrema, quadrature, integrators, FFT synthesis,
#               signal analysis, input validation, cooperative cancellation
#   parameters  the parameter set, its file format, writer and the thesis's published figures
#   wheelset    the 1-D continuum chain: torsion and bending models, receptances
#   contact     Hertz contact, Kalker coefficients, creep-force law
#   vertical    track, roughness, vehicle, wheel-rail vertical interaction
#   drive       motor, drive model, stationary regimes, linearised and time-domain responses
#   continuation  equilibria and periodic orbits continued in parameters: Hopf and fold points,
#               Floquet multipliers, folds of cycles, period doubling, two-parameter curves
#   case        the analysis case (the description every front-end shares) and its evaluation
set(WHEELSET_SOLVER_FAMILIES numerics parameters wheelset contact vertical drive continuation case)
set(WHEELSET_SOLVER_GLOBS)
foreach(family ${WHEELSET_SOLVER_FAMILIES})
  list(APPEND WHEELSET_SOLVER_GLOBS ${CMAKE_CURRENT_SOURCE_DIR}/src/${family}/*.cpp)
endforeach()
file(GLOB WHEELSET_SOLVER_SOURCES CONFIGURE_DEPENDS ${WHEELSET_SOLVER_GLOBS})
add_library(wheelset_solver ${WHEELSET_SOLVER_SOURCES} ${WHEELSET_EMBEDDED_CPP}
  ${WHEELSET_EMBEDDED_ROUGHNESS_CPP} ${WHEELSET_MODEL_HASH_CPP})
add_dependencies(wheelset_solver wheelset_git_revision wheelset_model_hash)
target_include_directories(wheelset_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(wheelset_solver PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/build_info)
# Eigen for the physics; nlohmann-json (header-only) for the analysis case's JSON form.
target_link_libraries(wheelset_solver PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Complex multiply/divide without the C99 Annex G inf/NaN recovery calls (__muldc3): inputs
# are validated finite, and the frequency-response loops are several times faster.
# g++ only: clang 14 has no such flag (the fuzz build, WHEELSET_FUZZ; it then calls __muldc3).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(wheelset_solver PRIVATE -fcx-limited-range)
endif()
# The rail receptance's line loop (track.cpp) vectorises only when sqrt need not set errno: its
# arguments are >= 0 by construction and errno is never read.
set_source_files_properties(src/vertical/track.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
