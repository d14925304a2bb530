# Restart across rank counts (docs/parallel.md, deliverable 5 of issue 17): a checkpoint
# written on NP_WRITE ranks resumes on each rank count of NP_RESUME (1: one process, without
# mpirun) to the files of the uninterrupted one-process run, bit for bit.
#  1. DECK runs to its end as one process (the reference), with the --set options SETS.
#  2. DECK runs with analysis.end_time = SHORT and output.checkpoint_interval = INTERVAL as one
#     process and on NP_WRITE ranks: the two checkpoint.lsma must be the same bytes (the file
#     of one process, in global numbering), at step CHECKPOINT_STEP (the last multiple of
#     INTERVAL before the short run's end; the short runs write rows and frames past it, which
#     the continuation cuts back).
#  3. A copy of the NP_WRITE folder is continued with --resume (SETS and the same
#     checkpoint_interval, the deck's end_time) on each count of NP_RESUME: timeseries.csv,
#     breaks.csv, the frames, the .pvd indexes and the final VTU files must be the reference's
#     bytes, and so must summary.json's final energies, probes and fracture counts; summary.json
#     must say "completed", resumed from CHECKPOINT_STEP, on that many ranks. The continuations
#     write checkpoints of their own after the resumed one: their last must be the same bytes
#     on every count.
# With MIN_BREAKS, the reference's breaks.csv must list at least that many springs and some
# of them after CHECKPOINT_STEP (so that a continuation that breaks nothing cannot pass).
# With REFUSE, then the continuations that must be refused on NP_WRITE ranks (exit 2, the message, the
# folder's timeseries.csv unchanged): a folder without a checkpoint, an end_time before the
# checkpoint's step, a deck that differs in a material constant.
# cmake -DLSMA=... -DMPIEXEC=... -DDECK=... -DOUT=... -DSETS=... -DSHORT=... -DINTERVAL=...
#       -DCHECKPOINT_STEP=... -DNP_WRITE=... -DNP_RESUME=... [-DMIN_BREAKS=...] [-DREFUSE=ON]
#       -P this
foreach(v LSMA MPIEXEC DECK OUT SHORT INTERVAL CHECKPOINT_STEP NP_WRITE NP_RESUME)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "distributed_resume.cmake: -D${v}= missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(set_args)
foreach(s IN LISTS SETS)
  list(APPEND set_args --set "${s}")
endforeach()
set(checkpoints --set output.checkpoint_interval=${INTERVAL})

# `lsma run ...` on np ranks (1: one process, without mpirun); fails the test unless exit 0.
function(lsma_on np)
  if(np EQUAL 1)
    set(launch)
  else()
    set(launch ${MPIEXEC} -np ${np} --oversubscribe)
  endif()
  execute_process(COMMAND ${launch} ${LSMA} run ${DECK} --quiet ${ARGN}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${np} rank(s), ${ARGN}: exit ${rc}: ${err}")
  endif()
endfunction()
function(same a b what)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${a} ${b} RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "${what}: ${a} and ${b} differ")
  endif()
endfunction()

lsma_on(1 --out ${OUT}/whole ${set_args})
lsma_on(1 --out ${OUT}/short_np1 ${set_args} --set analysis.end_time=${SHORT} ${checkpoints})
lsma_on(${NP_WRITE} --out ${OUT}/short_np${NP_WRITE} ${set_args}
        --set analysis.end_time=${SHORT} ${checkpoints})
same(${OUT}/short_np1/checkpoint.lsma ${OUT}/short_np${NP_WRITE}/checkpoint.lsma
     "checkpoint on ${NP_WRITE} ranks against one process")
file(READ ${OUT}/short_np1/summary.json json)
string(JSON short_steps GET "${json}" dynamics steps)
if(NOT short_steps GREATER CHECKPOINT_STEP)
  message(FATAL_ERROR "the short run took ${short_steps} steps, not more than the checkpoint's "
                      "${CHECKPOINT_STEP}: nothing of it is cut back")
endif()

file(STRINGS ${OUT}/whole/timeseries.csv rows)
list(LENGTH rows n_rows)
if(n_rows LESS 3)
  message(FATAL_ERROR "timeseries.csv has ${n_rows} lines: the run did not step")
endif()
if(DEFINED MIN_BREAKS)
  file(STRINGS ${OUT}/whole/breaks.csv breaks)
  list(POP_FRONT breaks)
  list(LENGTH breaks n_breaks)
  set(late 0)
  foreach(b IN LISTS breaks)
    string(REPLACE "," ";" fields "${b}")
    list(GET fields 1 step)
    if(step GREATER CHECKPOINT_STEP)
      math(EXPR late "${late} + 1")
    endif()
  endforeach()
  if(n_breaks LESS MIN_BREAKS OR late EQUAL 0)
    message(FATAL_ERROR "breaks.csv lists ${n_breaks} springs (want ${MIN_BREAKS} or more), "
                        "${late} after step ${CHECKPOINT_STEP} (want some)")
  endif()
endif()

file(READ ${OUT}/whole/summary.json json)
foreach(key energy probes fracture)
  string(JSON whole_${key} ERROR_VARIABLE no_key GET "${json}" ${key})
endforeach()
file(GLOB frames RELATIVE ${OUT}/whole ${OUT}/whole/frames/*.vtu ${OUT}/whole/*.pvd)
set(last_checkpoint)
foreach(np IN LISTS NP_RESUME)
  set(dir ${OUT}/resume_np${np})
  file(COPY ${OUT}/short_np${NP_WRITE}/ DESTINATION ${dir})
  lsma_on(${np} --resume ${dir} ${set_args} ${checkpoints})
  file(GLOB resumed_frames RELATIVE ${dir} ${dir}/frames/*.vtu ${dir}/*.pvd)
  if(NOT resumed_frames STREQUAL frames)
    message(FATAL_ERROR "resumed on ${np}: frames ${resumed_frames}, the whole run's ${frames}")
  endif()
  foreach(f timeseries.csv breaks.csv lattice.vtu springs.vtu ${frames})
    if(EXISTS ${OUT}/whole/${f} OR EXISTS ${dir}/${f})
      same(${OUT}/whole/${f} ${dir}/${f} "${f}: resumed on ${np} against the whole run")
    endif()
  endforeach()
  file(READ ${dir}/summary.json json)
  foreach(key energy probes fracture)
    string(JSON got ERROR_VARIABLE no_key GET "${json}" ${key})
    if(NOT got STREQUAL whole_${key})
      message(FATAL_ERROR "summary.json ${key}: resumed on ${np} gives ${got}, the whole run "
                          "${whole_${key}}")
    endif()
  endforeach()
  string(JSON ranks GET "${json}" ranks)
  string(JSON status GET "${json}" status)
  string(JSON from GET "${json}" resumed_from_step)
  if(NOT ranks EQUAL np OR NOT status STREQUAL "completed" OR NOT from EQUAL CHECKPOINT_STEP)
    message(FATAL_ERROR "resumed on ${np}: summary.json ranks ${ranks}, status ${status}, "
                        "resumed_from_step ${from} (want ${np}, completed, ${CHECKPOINT_STEP})")
  endif()
  if(last_checkpoint)
    same(${last_checkpoint} ${dir}/checkpoint.lsma "the continuations' last checkpoints")
  endif()
  set(last_checkpoint ${dir}/checkpoint.lsma)
endforeach()

# The continuations refused on NP_WRITE ranks: exit 2 with the message, the folder unchanged.
if(NOT REFUSE)
  return()
endif()
set(refused ${OUT}/refused)
file(COPY ${OUT}/short_np${NP_WRITE}/ DESTINATION ${refused})
file(REMOVE ${refused}/checkpoint.lsma)
file(COPY ${OUT}/short_np${NP_WRITE}/ DESTINATION ${OUT}/kept)
foreach(case
    "${refused}|no checkpoint to resume from"
    "${OUT}/kept|analysis.end_time=1.0e-9|is before the checkpoint's time"
    "${OUT}/kept|material.1.E=1.0e9|written by a run of another deck: key 'material.0.E'")
  string(REPLACE "|" ";" parts "${case}")
  list(POP_FRONT parts dir)
  list(POP_BACK parts text)
  set(options)
  foreach(o IN LISTS parts)
    list(APPEND options --set "${o}")
  endforeach()
  file(SHA256 ${dir}/timeseries.csv before)
  execute_process(COMMAND ${MPIEXEC} -np ${NP_WRITE} --oversubscribe ${LSMA} run ${DECK}
                          --resume ${dir} --quiet ${set_args} ${options}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(FIND "${err}" "${text}" at)
  file(SHA256 ${dir}/timeseries.csv after)
  if(NOT rc EQUAL 2 OR at LESS 0 OR NOT before STREQUAL after)
    message(FATAL_ERROR "--resume ${dir} ${options}: exit ${rc} (want 2), stderr `${err}` "
                        "(want `${text}`), timeseries.csv changed: ${before} ${after}")
  endif()
endforeach()
