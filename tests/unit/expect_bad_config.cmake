# A service started on a config directory with one bad value exits 2 and names the file, the key and
# the allowed values. Copies CONFIG_SRC to WORK_DIR, replaces the first FIND in FILE by REPLACE, runs
# EXE --config WORK_DIR --insecure ARGS (no keystore needed: it must stop before any DDS), and checks
# rc == 2 and that stdout+stderr match EXPECT_MESSAGE (a regex).
file(REMOVE_RECURSE ${WORK_DIR})
file(COPY ${CONFIG_SRC}/ DESTINATION ${WORK_DIR})
file(READ ${WORK_DIR}/${FILE} text)
string(FIND "${text}" "${FIND}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "'${FIND}' not in ${CONFIG_SRC}/${FILE}: the test no longer breaks anything")
endif()
string(LENGTH "${FIND}" find_length)
string(SUBSTRING "${text}" 0 ${at} before)
math(EXPR after_at "${at} + ${find_length}")
string(SUBSTRING "${text}" ${after_at} -1 after)
set(text "${before}${REPLACE}${after}")
file(WRITE ${WORK_DIR}/${FILE} "${text}")
execute_process(COMMAND ${EXE} --config ${WORK_DIR} --insecure ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "exit code ${rc}, expected 2\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_MESSAGE}")
  message(FATAL_ERROR "output does not match '${EXPECT_MESSAGE}'\nstdout: ${out}\nstderr: ${err}")
endif()
