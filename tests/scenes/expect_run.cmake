# Runs a command for CTest and checks how it ended: its exit status and what it printed, which
# PASS_REGULAR_EXPRESSION alone cannot (a test with one passes whatever the status).
#   CMD:     the command, a ;-separated list
#   STATUS:  the exit status it must end with
#   STDOUT:  a regular expression its whole standard output must match (optional)
#   STDERR:  a regular expression its whole standard error must match (optional)
#   ABSENT:  a path removed first that must not exist afterwards (optional): a failed run wrote
#            nothing
#   FRESH:   a path removed first (optional): what the run writes there is its own
if(DEFINED ABSENT)
  file(REMOVE_RECURSE "${ABSENT}")
endif()
if(DEFINED FRESH)
  file(REMOVE_RECURSE "${FRESH}")
endif()
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${rc}" STREQUAL "${STATUS}")
  message(FATAL_ERROR "expected exit status ${STATUS}, got ${rc}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED STDOUT AND NOT out MATCHES "${STDOUT}")
  message(FATAL_ERROR "stdout does not match '${STDOUT}':\n${out}")
endif()
if(DEFINED STDERR AND NOT err MATCHES "${STDERR}")
  message(FATAL_ERROR "stderr does not match '${STDERR}':\n${err}")
endif()
if(DEFINED ABSENT AND EXISTS "${ABSENT}")
  message(FATAL_ERROR "the run left ${ABSENT} behind")
endif()
