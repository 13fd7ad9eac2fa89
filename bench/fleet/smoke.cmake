# bench.fleet_smoke: runs fzm-bench-fleet on ROBOTS (comma-separated) for
# STEPS steps, both deployments, and checks that it ended with status 0 (every
# run reached its steps without a lockstep timeout and every process ended by
# itself) and printed one "ok" row per robot count and deployment with STEPS
# steps. No timing is checked.
execute_process(COMMAND ${BENCH} --robots ${ROBOTS} --steps ${STEPS} --deployments per-robot,shared
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 280)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fzm-bench-fleet ended with ${rc}:\n${err}")
endif()
string(REPLACE "," ";" counts "${ROBOTS}")
foreach(n IN LISTS counts)
  foreach(d per-robot shared)
    if(NOT out MATCHES "\n\\| ${d} \\| ${n} \\| ${STEPS} \\| [^\n]*\\| ok \\|\n")
      message(FATAL_ERROR "no ok row for ${d}, ${n} robot(s), ${STEPS} steps in:\n${out}\n${err}")
    endif()
  endforeach()
endforeach()
