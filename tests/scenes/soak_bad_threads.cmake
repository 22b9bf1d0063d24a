# `herd soak --lp-threads 99`: rejected before anything is made. Prints herd's error line, then
# "exit N, no folder" when the exit status is N and the output folder was not created.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CMD} soak --seconds 2 --lp-threads 99 --out ${OUT}
                RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_VARIABLE output)
message("${output}${error}")
if(EXISTS ${OUT})
  message("exit ${status}, folder made")
else()
  message("exit ${status}, no folder")
endif()
