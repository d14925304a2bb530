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
#     checkpoint_interval, the deck's end_time) on each count of NP_RESUME: timeseries.csv and
#     breaks.csv must be the reference's bytes, so must the frames after the checkpoint that
#     one process writes, every frame must hold the reference's cells and values as VTK reads
#     it (compare_pieces.py, with PYTHON: a python3 with vtk9 and numpy; the frames before the
#     checkpoint are the NP_WRITE-rank run's pieces), and summary.json's final energies, probes
#     and fracture counts must be the reference's text; summary.json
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
#       [-DPYTHON=...] -P this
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
file(GLOB frames RELATIVE ${OUT}/whole ${OUT}/whole/frames/*.vtu)
set(last_checkpoint)
foreach(np IN LISTS NP_RESUME)
  set(dir ${OUT}/resume_np${np})
  file(COPY ${OUT}/short_np${NP_WRITE}/ DESTINATION ${dir})
  lsma_on(${np} --resume ${dir} ${set_args} ${checkpoints})
  foreach(f timeseries.csv breaks.csv)
    if(EXISTS ${OUT}/whole/${f} OR EXISTS ${dir}/${f})
      same(${OUT}/whole/${f} ${dir}/${f} "${f}: resumed on ${np} against the whole run")
    endif()
  endforeach()
  # The frames after the checkpoint, where the continuation writes one process's files: the
  # reference's bytes (those before it are the NP_WRITE-rank run's pieces).
  if(np EQUAL 1)
    foreach(f ${frames})
      string(REGEX MATCH "_([0-9]+)\\.vtu$" at "${f}")
      if(at AND CMAKE_MATCH_1 GREATER CHECKPOINT_STEP)
        same(${OUT}/whole/${f} ${dir}/${f} "${f}: resumed on ${np} against the whole run")
      endif()
    endforeach()
  endif()
  # Every frame as VTK reads it: the .pvd's times and files, each frame's cells and values.
  if(PYTHON)
    execute_process(COMMAND ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/compare_pieces.py ${OUT}/whole
                            ${dir}
                    RESULT_VARIABLE differ OUTPUT_VARIABLE report ERROR_VARIABLE report)
    if(differ)
      message(FATAL_ERROR "the frames: resumed on ${np} differ from the whole run:\n${report}")
    endif()
  else()
    message(STATUS "the frames are read back only with a python3 with vtk9 and numpy")
  endif()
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
