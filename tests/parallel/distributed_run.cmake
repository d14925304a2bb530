# The distributed run against one process (docs/parallel.md, deliverable 2 of issue 17): runs
# DECK once as one process and once under `mpirun -np NP`, both with the --set options SETS
# (a ;-list), and fails unless timeseries.csv, breaks.csv, every frame (frames/*.vtu, the
# .pvd indexes) and the final lattice.vtu / springs.vtu are the same bytes, so are
# summary.json's final energies, probes and fracture counts, summary.json records "ranks" 1
# and NP, and the series has more than its row of step 0 (so that a run that stops at once
# cannot pass). With MIN_BREAKS, one process's breaks.csv must list at least that many
# springs (so that a fracture run that breaks nothing cannot pass). Then every refusal of the
# distributed run (REFUSE: a ;-list of "set-option|...|text of the message") must exit 2 with
# its message and write nothing.
# cmake -DLSMA=... -DMPIEXEC=... -DNP=... -DDECK=... -DOUT=... -DSETS=... -DREFUSE=...
#       [-DMIN_BREAKS=...] -P this
foreach(v LSMA MPIEXEC NP DECK OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "distributed_run.cmake: -D${v}= missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(set_args)
foreach(s IN LISTS SETS)
  list(APPEND set_args --set "${s}")
endforeach()

execute_process(COMMAND ${LSMA} run ${DECK} --out ${OUT}/one --quiet ${set_args}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "one process: exit ${rc}: ${err}")
endif()
execute_process(COMMAND ${MPIEXEC} -np ${NP} --oversubscribe ${LSMA} run ${DECK}
                        --out ${OUT}/np${NP} --quiet ${set_args}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun -np ${NP}: exit ${rc}: ${err}")
endif()

file(GLOB frames RELATIVE ${OUT}/one ${OUT}/one/frames/*.vtu ${OUT}/one/*.pvd)
foreach(f timeseries.csv breaks.csv lattice.vtu springs.vtu ${frames})
  if(EXISTS ${OUT}/one/${f} OR EXISTS ${OUT}/np${NP}/${f})
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/one/${f} ${OUT}/np${NP}/${f}
                    RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      message(FATAL_ERROR "${f}: mpirun -np ${NP} differs from one process (${OUT})")
    endif()
  endif()
endforeach()
file(STRINGS ${OUT}/one/timeseries.csv rows)
list(LENGTH rows n_rows)
if(n_rows LESS 3)
  message(FATAL_ERROR "timeseries.csv has ${n_rows} lines: the run did not step")
endif()
if(DEFINED MIN_BREAKS)
  file(STRINGS ${OUT}/one/breaks.csv breaks)
  list(LENGTH breaks n_breaks)
  math(EXPR n_breaks "${n_breaks} - 1")
  if(n_breaks LESS MIN_BREAKS)
    message(FATAL_ERROR "breaks.csv lists ${n_breaks} springs (want ${MIN_BREAKS} or more)")
  endif()
endif()
# The final energies and probes in summary.json: the doubles with all their digits (the CSV
# rows print 10), so that a sum taken in another order shows there.
foreach(run one np${NP})
  file(READ ${OUT}/${run}/summary.json json)
  foreach(key energy probes fracture)
    string(JSON ${run}_${key} ERROR_VARIABLE no_key GET "${json}" ${key})
  endforeach()
endforeach()
foreach(key energy probes fracture)
  if(NOT one_${key} STREQUAL np${NP}_${key})
    message(FATAL_ERROR "summary.json ${key}: mpirun -np ${NP} gives ${np${NP}_${key}}, one "
                        "process ${one_${key}}")
  endif()
endforeach()
foreach(run one np${NP})
  file(READ ${OUT}/${run}/summary.json json)
  string(JSON ranks GET "${json}" ranks)
  string(JSON status GET "${json}" status)
  if(run STREQUAL "one")
    set(want 1)
  else()
    set(want ${NP})
  endif()
  if(NOT ranks EQUAL want OR NOT status STREQUAL "completed")
    message(FATAL_ERROR "${run}/summary.json: ranks ${ranks} (want ${want}), status ${status}")
  endif()
endforeach()

set(k 0)
foreach(case IN LISTS REFUSE)
  string(REPLACE "|" ";" parts "${case}")
  list(POP_BACK parts text)
  set(options)
  foreach(o IN LISTS parts)
    list(APPEND options --set "${o}")
  endforeach()
  math(EXPR k "${k} + 1")
  execute_process(COMMAND ${MPIEXEC} -np ${NP} --oversubscribe ${LSMA} run ${DECK}
                          --out ${OUT}/refused${k} --quiet ${set_args} ${options}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(FIND "${err}" "${text}" at)
  if(NOT rc EQUAL 2 OR at LESS 0)
    message(FATAL_ERROR "${options}: exit ${rc} (want 2), stderr `${err}` (want `${text}`)")
  endif()
  if(EXISTS ${OUT}/refused${k})
    message(FATAL_ERROR "${options}: refused, yet ${OUT}/refused${k} was written")
  endif()
endforeach()

# The refusal no --set makes, with the same REFUSE switch: another command under mpirun.
if(REFUSE)
  execute_process(COMMAND ${MPIEXEC} -np ${NP} --oversubscribe ${LSMA} audit ${DECK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${err}" "lsma audit runs in one process" at)
  if(NOT rc EQUAL 2 OR at LESS 0)
    message(FATAL_ERROR "mpirun lsma audit: exit ${rc} (want 2), stderr `${err}`")
  endif()
endif()
