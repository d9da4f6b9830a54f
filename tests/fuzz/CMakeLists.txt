# Fuzz targets for the case parser and the server's request validation (README "Fuzzing").
# -DWHEELSET_FUZZ=ON (clang): libFuzzer executables, run by scripts/fuzz.sh. Otherwise the same
# harnesses with a replay main(): CTest runs the committed corpus and regression inputs once.
set(WHEELSET_FUZZ_TARGETS case_parser request_validation)
set(WHEELSET_FUZZ_LIBS_case_parser wheelset_solver)
set(WHEELSET_FUZZ_LIBS_request_validation wheelset_server_core)

foreach(t ${WHEELSET_FUZZ_TARGETS})
  if(WHEELSET_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay_${t} COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz.replay_${t} PROPERTIES LABELS "fuzz" TIMEOUT 60)
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${WHEELSET_FUZZ_LIBS_${t}})
endforeach()

# Writes the seed corpora (by hand: fuzz_write_seeds tests/fuzz/corpus).
if(WHEELSET_FUZZ)
  add_executable(fuzz_write_seeds fuzz_write_seeds.cpp)
  target_link_libraries(fuzz_write_seeds PRIVATE wheelset_solver wheelset_proto)
endif()
