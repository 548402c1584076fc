# One fuzz target per parser at the edge (fuzz_targets.hpp). In every build each target is also
# a replay program run over its seed corpus (ctest fuzz_replay_*: the corpus stays answered).
# With -DCUSPIDAL_FUZZ=ON under clang (README, "Fuzzing") each is a libFuzzer binary, and ctest
# -L fuzz fuzzes each for CUSPIDAL_FUZZ_SECONDS (label `fuzz`; CI skips it: it is not built there).
set(FUZZ_TARGETS json number records geometry output_line)
set(CUSPIDAL_FUZZ_SECONDS 60 CACHE STRING "seconds each fuzz target runs under ctest -L fuzz")
foreach(name ${FUZZ_TARGETS})
  add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} cuspidal_batch)
  add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(CUSPIDAL_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} cuspidal_batch)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # New inputs go to the build's own corpus folder; the seeds in the tree are only read.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/findings)
    add_test(NAME fuzz_${name}
             COMMAND fuzz_${name} -max_total_time=${CUSPIDAL_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                     -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/findings/${name}-
                     ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 0)
  endif()
endforeach()
