# A man page from a program's --help and --version (help2man), gzipped as lintian wants it
# (gzip -9n: no name or time stamp in the header, so the package is reproducible).
# cmake -DHELP2MAN=... -DPROGRAM=... -DSUMMARY=... -DOUT=<dir>/<name>.1.gz -P make_man_page.cmake
foreach(v HELP2MAN PROGRAM SUMMARY OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "make_man_page.cmake: -D${v}=... is required")
  endif()
endforeach()
string(REGEX REPLACE "\\.gz$" "" page "${OUT}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --name=${SUMMARY} --output=${page} ${PROGRAM}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man ${PROGRAM} failed (${rc}): ${err}")
endif()
execute_process(COMMAND gzip -9nf ${page} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip -9n ${page} failed (${rc})")
endif()
