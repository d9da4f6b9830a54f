# cmake -DSOURCE_DIR=DIR -DGIT_EXECUTABLE=git -DPROJECT_VERSION=V -DINPUT=in -DOUTPUT=hpp -P git_revision.cmake
# The source's git revision, `git describe --always --dirty`, into the build-info header (INPUT
# configured to OUTPUT, rewritten only when it changes). Run at every build (solver/CMakeLists.txt),
# so that a commit, a checkout or an edit making the tree dirty is seen without reconfiguring;
# "unknown" without git or a .git (a tarball).
set(WHEELSET_GIT_REVISION unknown)
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE git_revision OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE git_result ERROR_QUIET)
  # "-dirty" as `git describe --dirty` adds it (a tracked file changed), but read without taking
  # the index lock (`describe --dirty` refreshes the index): a build never blocks a `git add`.
  execute_process(COMMAND ${CMAKE_COMMAND} -E env GIT_OPTIONAL_LOCKS=0 "${GIT_EXECUTABLE}" status --porcelain
                          --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE git_changes OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status_result ERROR_QUIET)
  if(git_result EQUAL 0 AND status_result EQUAL 0 AND NOT git_revision STREQUAL "")
    set(WHEELSET_GIT_REVISION "${git_revision}")
    if(NOT git_changes STREQUAL "")
      string(APPEND WHEELSET_GIT_REVISION "-dirty")
    endif()
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
