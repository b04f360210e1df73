# Runs a libFuzzer target from its committed seed corpus: the folder it
# writes what it finds into is emptied first, so each run starts alike.
# cmake -DFUZZER=EXE -DFOUND=DIR -DSEEDS=DIR -DDICT=FILE -DSECONDS=N -P run_fuzzer.cmake
file(REMOVE_RECURSE ${FOUND})
file(MAKE_DIRECTORY ${FOUND})
# -timeout and -rss_limit_mb: one input taking 30 s or 2 GB is a finding.
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=30 -rss_limit_mb=2048 -seed=1
                        -print_final_stats=1 -dict=${DICT} ${FOUND} ${SEEDS}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (${rc}); the input is in the working directory")
endif()
