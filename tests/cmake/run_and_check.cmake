# ctest helper: run a command, then check its exit status and its output.
#   cmake -DCMD="prog;arg;..." -DEXPECT=ok|fail -DREGEX=<must match> [-DNOT_REGEX=<must not>]
#         [-DWORKDIR=dir] -P run_and_check.cmake
# ctest's own PASS_REGULAR_EXPRESSION ignores the exit status; a refused plugin must do both:
# stop the run (non-zero status) and say why.
if(NOT WORKDIR)
  set(WORKDIR "${CMAKE_CURRENT_BINARY_DIR}")
endif()
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND ${CMD} WORKING_DIRECTORY "${WORKDIR}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 600)
set(all "${out}${err}")
message("${all}")
if(EXPECT STREQUAL "ok" AND NOT rc EQUAL 0)
  message(FATAL_ERROR "expected success, got exit status '${rc}'")
elseif(EXPECT STREQUAL "fail" AND rc EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit status, got 0")
endif()
if(REGEX AND NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'")
endif()
if(NOT_REGEX AND all MATCHES "${NOT_REGEX}")
  message(FATAL_ERROR "output matches forbidden '${NOT_REGEX}'")
endif()
