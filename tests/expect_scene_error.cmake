# Runs floe on a scene with a typo; it must exit 2 and name file, line and key.
execute_process(COMMAND ${FLOE} run ${SCENE} RESULT_VARIABLE code ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT code EQUAL 2)
  message(FATAL_ERROR "exit code ${code}, expected 2; stderr: ${err}")
endif()
if(NOT err MATCHES "typo.yaml:7: time.fsp: unknown key")
  message(FATAL_ERROR "the message does not name file, line and key: ${err}")
endif()
