# The distributed run against one process (docs/parallel.md, deliverable 2 of issue 17): runs
# DECK once as one process and once under `mpirun -np NP`, both with the --set options SETS
# (a ;-list), and fails unless timeseries.csv and breaks.csv are the same bytes, so are
# summary.json's final energies, probes and fracture counts, summary.json records "ranks" 1
# and NP, and the series has more than its row of step 0 (so that a run that stops at once
# cannot pass). The frames, in pieces under mpirun (a .pvtu per frame), are read back with VTK
# by compare_pieces.py (PYTHON: a python3 with vtk9 and numpy), which fails unless they hold
# one process's cells once each and its values exactly. With MIN_BREAKS, one process's breaks.csv must list at least that many
# springs (so that a fracture run that breaks nothing cannot pass). Then every refusal of the
# distributed run (REFUSE: a ;-list of "set-option|...|text of the message") must exit 2 with
# its message and write nothing. With EXIT (a run stopped by the runaway guard: exit 3), both
# runs must exit with it, their summary.json "failed" with the same reason (the guard's message,
# which names the step, the point and the quantity), and the other checks hold for what they
# wrote before the stop.
# cmake -DLSMA=... -DMPIEXEC=... -DNP=... -DDECK=... -DOUT=... -DSETS=... -DREFUSE=...
#       [-DMIN_BREAKS=...] [-DEXIT=...] -DPYTHON=... -P this
foreach(v LSMA MPIEXEC NP DECK OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "distributed_run.cmake: -D${v}= missing")
  endif()
endforeach()
if(NOT DEFINED EXIT OR EXIT STREQUAL "")
  set(EXIT 0)
endif()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(set_args)
foreach(s IN LISTS SETS)
  list(APPEND set_args --set "${s}")
endforeach()

execute_process(COMMAND ${LSMA} run ${DECK} --out ${OUT}/one --quiet ${set_args}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL EXIT)
  message(FATAL_ERROR "one process: exit ${rc} (want ${EXIT}): ${err}")
endif()
execute_process(COMMAND ${MPIEXEC} -np ${NP} --oversubscribe ${LSMA} run ${DECK}
                        --out ${OUT}/np${NP} --quiet ${set_args}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL EXIT)
  message(FATAL_ERROR "mpirun -np ${NP}: exit ${rc} (want ${EXIT}): ${err}")
endif()

foreach(f timeseries.csv breaks.csv)
  if(EXISTS ${OUT}/one/${f} OR EXISTS ${OUT}/np${NP}/${f})
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/one/${f} ${OUT}/np${NP}/${f}
                    RESULT_VARIABLE same)
    if(NOT same EQUAL 0)
      message(FATAL_ERROR "${f}: mpirun -np ${NP} differs from one process (${OUT})")
    endif()
  endif()
endforeach()
if(NOT PYTHON)
  message(STATUS "the frames are not compared: no python3 with vtk9 and numpy")
elseif(EXISTS ${OUT}/one/lattice.pvd OR EXISTS ${OUT}/one/lattice.vtu)
  execute_process(COMMAND ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/compare_pieces.py ${OUT}/one
                          ${OUT}/np${NP}
                  RESULT_VARIABLE same OUTPUT_VARIABLE report ERROR_VARIABLE report)
  if(NOT same EQUAL 0)
    message(FATAL_ERROR "the frames: mpirun -np ${NP} differs from one process:\n${report}")
  endif()
endif()
file(STRINGS ${OUT}/one/timeseries.csv rows)
list(LENGTH rows n_rows)
if(n_rows LESS 3 AND EXIT EQUAL 0)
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
  if(EXIT EQUAL 0)
    set(want_status completed)
  else()
    set(want_status failed)
  endif()
  if(NOT ranks EQUAL want OR NOT status STREQUAL want_status)
    message(FATAL_ERROR "${run}/summary.json: ranks ${ranks} (want ${want}), status ${status}")
  endif()
  string(JSON ${run}_reason GET "${json}" reason)
endforeach()
if(NOT one_reason STREQUAL np${NP}_reason)
  message(FATAL_ERROR "summary.json reason: mpirun -np ${NP} gives '${np${NP}_reason}', one "
                      "process '${one_reason}'")
endif()
if(NOT EXIT EQUAL 0)
  return()  # a failed run's summary has no "distributed" block: it ended before
endif()

# summary.json "distributed": every point owned once, and what the ranks send is what they
# receive.
file(READ ${OUT}/np${NP}/summary.json json)
string(JSON nodes GET "${json}" nodes)
string(JSON n_ranks LENGTH "${json}" distributed per_rank)
set(owned 0)
set(sent 0)
set(received 0)
math(EXPR last "${n_ranks} - 1")
foreach(q RANGE ${last})
  string(JSON o GET "${json}" distributed per_rank ${q} owned_points)
  string(JSON s GET "${json}" distributed per_rank ${q} sent_bytes_per_step)
  string(JSON r GET "${json}" distributed per_rank ${q} received_bytes_per_step)
  math(EXPR owned "${owned} + ${o}")
  math(EXPR sent "${sent} + ${s}")
  math(EXPR received "${received} + ${r}")
endforeach()
if(NOT n_ranks EQUAL NP OR NOT owned EQUAL nodes OR NOT sent EQUAL received OR sent EQUAL 0)
  message(FATAL_ERROR "summary.json distributed: ${n_ranks} ranks own ${owned} of ${nodes} "
                      "points, send ${sent} bytes a step and receive ${received}")
endif()

# `lsma partition` counts the run's own halo.
execute_process(COMMAND ${LSMA} partition ${DECK} --ranks ${NP} --json ${OUT}/partition.json
                        ${set_args}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
file(READ ${OUT}/partition.json report)
string(JSON predicted GET "${report}" 0 halo_bytes_per_step)
string(JSON measured GET "${json}" distributed halo_bytes_per_step)
if(NOT rc EQUAL 0 OR NOT predicted EQUAL measured)
  message(FATAL_ERROR "lsma partition --ranks ${NP}: exit ${rc}, ${predicted} halo bytes per "
                      "step; the run sent ${measured} ${err}")
endif()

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
