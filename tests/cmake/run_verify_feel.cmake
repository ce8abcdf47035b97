# `bmds verify MODEL --demos CSV` reports what a robot feels when the demos carry velocities,
# and says it did not measure it when they do not. Variables: BMDS, OUT (a folder), MODEL.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
function(verify_with demos pattern)
  execute_process(COMMAND ${BMDS} verify ${MODEL} --demos ${demos} --grid 4 --fine-grid 0
                          --random 0
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "bmds verify --demos ${demos}: exit ${rc}, expected '${pattern}':\n"
                        "${out}${err}")
  endif()
endfunction()
execute_process(COMMAND ${BMDS} example -o ${OUT}/example.csv RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bmds example failed")
endif()
set(number "[0-9]+(\\.[0-9]+)?(e-?[0-9]+)?")
verify_with(${OUT}/example.csv
            "what a robot feels.*speed at most ${number} x, velocity jump.*at most ${number} x")
# The control: positions only (the trainer would differentiate them; verify does not).
file(WRITE ${OUT}/positions.csv "demo,t,x1,x2\n1,0,1,1\n1,0.5,0.5,0.5\n1,1,0,0\n")
verify_with(${OUT}/positions.csv "what a robot feels: not measured")
