find_package(GTest REQUIRED)
include(GoogleTest)

# One test program; test files mirror src/. The example decks' tests are lsma_example_tests
# (below).
add_executable(lsma_tests
  core/test_error.cpp
  core/test_exact_sum.cpp
  fem/test_materials.cpp
  fem/test_cst.cpp
  fem/test_allman.cpp
  fem/test_opt.cpp
  mesh/test_structured_mesh.cpp
  mesh/test_gmsh_reader.cpp
  mesh/test_mesh_check.cpp
  mapping/test_spring_mapping.cpp
  mapping/test_node_frame_linear_form.cpp
  statics/test_static_solver.cpp
  statics/test_sequentially_linear.cpp
  run/test_nonlinear_analysis.cpp
  run/test_force_probes.cpp
  run/test_stop_rules.cpp
  run/test_checkpoint.cpp
  run/test_run_guard.cpp
  run/test_thread_tuner.cpp
  io/test_deck_errors.cpp
  io/test_deck_overrides.cpp
  io/test_utf8.cpp
  cli/test_cli.cpp
  cli/test_crack_cli.cpp
  cli/test_run_control.cpp
  cli/test_run_state.cpp
  bc/test_time_function.cpp
  bc/test_edge_loads.cpp
  dynamics/test_explicit_dynamics.cpp
  dynamics/test_ledger_check.cpp
  dynamics/test_rigid_walls.cpp
  forces/test_node_frame_forces.cpp
  forces/test_element_corotated_energy.cpp
  forces/test_linear_kernel.cpp
  fracture/test_breaking.cpp
  fracture/test_energy_consistent_fracture.cpp
  fracture/test_softening.cpp
  fracture/test_softening_threads.cpp
  fracture/test_dynamic_increase.cpp
  fracture/test_softening_measure.cpp
  fracture/test_softening_step.cpp
  fracture/test_crack_analytics.cpp
  fracture/test_crack_tracker.cpp
  verify/test_cantilever.cpp
  verify/test_elastica.cpp
  verify/test_waves.cpp
  verify/test_rotation_study.cpp
  verify/test_follower.cpp
  verify/test_ct.cpp
  verify/test_ct_findings.cpp
  verify/test_fracture_study.cpp
  output/test_vtu_writer.cpp
  output/test_vtu_readback.cpp
)
target_link_libraries(lsma_tests PRIVATE lsma_studies GTest::gtest GTest::gtest_main)
# The headers most test files include, parsed once per build instead of once per file (GoogleTest
# and nlohmann/json take 2.6 and 3.7 s a file under the sanitizers, measured with g++ 12).
set(lsma_test_headers <gtest/gtest.h> <nlohmann/json.hpp> <filesystem> <fstream> <sstream>
                      <string> <vector> <algorithm> <cmath>)
target_precompile_headers(lsma_tests PRIVATE ${lsma_test_headers})
target_compile_definitions(lsma_tests PRIVATE
  LSMA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LSMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LSMA_EXE="$<TARGET_FILE:lsma>")
add_dependencies(lsma_tests lsma)
# The VTU read-back test (output/test_vtu_readback.cpp) reads the files with VTK's own reader
# through python3-vtk9 (and numpy); without them it is skipped, saying so.
find_program(LSMA_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LSMA_PYTHON3)
  execute_process(COMMAND ${LSMA_PYTHON3} -c "import vtkmodules.vtkIOXML, numpy"
                  RESULT_VARIABLE lsma_python_vtk OUTPUT_QUIET ERROR_QUIET)
endif()
if(LSMA_PYTHON3 AND lsma_python_vtk EQUAL 0)
  target_compile_definitions(lsma_tests PRIVATE LSMA_PYTHON_VTK="${LSMA_PYTHON3}")
else()
  message(STATUS "python3-vtk9 not found: the VTU read-back test will be skipped")
endif()
# ctest -j N runs N test processes at once: with OpenMP's default team of one thread per
# core each, the threads outnumber the cores and every barrier of a step can wait a time
# slice (a 1e5-step test went from 3 s to 136 s). One thread per test process; the tests of
# thread independence set their thread counts themselves, and their idle threads wait
# passively (spinning threads of two test processes on two cores slowed them 10x).
gtest_discover_tests(lsma_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
  "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")

# The example decks: each read and built, the commands their comments give (`# Run:` and the
# like) run as written from a scratch folder, one test per deck, their meshes remade, and the
# decks' answers (tests/examples/). Label "examples": about a minute on one Release thread, and
# several under the sanitizers, which .ci/run's sanitizer build skips (-LE examples): they
# run through code the studies' and the units' tests run there too. Listed when ctest runs, so
# a new deck is a new test without a rebuild.
add_executable(lsma_example_tests examples/test_examples.cpp examples/test_example_commands.cpp
                                  examples/test_example_meshes.cpp)
target_link_libraries(lsma_example_tests PRIVATE lsma_studies GTest::gtest GTest::gtest_main)
target_compile_definitions(lsma_example_tests PRIVATE
  LSMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LSMA_EXE="$<TARGET_FILE:lsma>")
add_dependencies(lsma_example_tests lsma)
# The committed meshes are remade by their .geo comments' commands where the Gmsh they name is
# installed (examples/test_example_meshes.cpp); without Gmsh that test is skipped.
find_program(LSMA_GMSH_EXE gmsh)
if(LSMA_GMSH_EXE)
  execute_process(COMMAND ${LSMA_GMSH_EXE} --version OUTPUT_VARIABLE lsma_gmsh_version
                  ERROR_VARIABLE lsma_gmsh_version OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_STRIP_TRAILING_WHITESPACE)
  target_compile_definitions(lsma_example_tests PRIVATE LSMA_GMSH="${LSMA_GMSH_EXE}"
                             LSMA_GMSH_VERSION="${lsma_gmsh_version}")
endif()
gtest_discover_tests(lsma_example_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS examples ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive" TIMEOUT 900)

# The Python module (python/, docs/python.md) against the CLI: tests/python/test_lsma.py, with
# /usr/bin/python3 (the interpreter the module is built for). Label "python"; not listed when
# the module is not built (LSMA_PYTHON off, or the sanitizer build).
if(TARGET lsma_python)
  add_test(NAME python.module COMMAND ${Python_EXECUTABLE}
                                      ${CMAKE_CURRENT_SOURCE_DIR}/python/test_lsma.py)
  set_tests_properties(python.module PROPERTIES LABELS python TIMEOUT 120 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LSMA_EXE=$<TARGET_FILE:lsma>;LSMA_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # The example decks through Python and through the CLI, file for file
  # (tests/python/test_cli_parity.py; docs/python.md "Same results as the CLI"). About 20 s.
  add_test(NAME python.cli_parity COMMAND ${Python_EXECUTABLE}
                                          ${CMAKE_CURRENT_SOURCE_DIR}/python/test_cli_parity.py)
  set_tests_properties(python.cli_parity PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LSMA_EXE=$<TARGET_FILE:lsma>;LSMA_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  # examples/python/weibull_ct.py run as its header says (8 seeds) and its outputs checked
  # (tests/python/test_weibull_example.py). About 15 s. It draws with matplotlib: without it
  # the test is not listed, saying so.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import matplotlib"
                  RESULT_VARIABLE lsma_python_matplotlib OUTPUT_QUIET ERROR_QUIET)
  if(lsma_python_matplotlib EQUAL 0)
    add_test(NAME python.example_weibull_ct COMMAND ${Python_EXECUTABLE}
             ${CMAKE_CURRENT_SOURCE_DIR}/python/test_weibull_example.py)
    set_tests_properties(python.example_weibull_ct PROPERTIES LABELS "python;examples" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LSMA_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  else()
    message(STATUS "matplotlib not found for ${Python_EXECUTABLE}: python.example_weibull_ct is not listed")
  endif()
  # lsma.verify, lsma.studies and lsma.crack against `lsma verify` and `lsma crack`
  # (tests/python/test_studies.py): the cheap studies only, and one short CT run.
  add_test(NAME python.studies COMMAND ${Python_EXECUTABLE}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/python/test_studies.py)
  set_tests_properties(python.studies PROPERTIES LABELS python TIMEOUT 180 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LSMA_EXE=$<TARGET_FILE:lsma>;LSMA_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endif()

# Distributed runs (docs/parallel.md), with LSMA_MPI: the partition's invariants in lsma_tests
# (MPI-free), and the halo exchange under mpirun on 2 and 3 ranks (a few seconds each).
# Open MPI refuses to run as root without its two variables, and --oversubscribe lets 3 ranks
# share 2 cores.
if(LSMA_MPI)
  # Under the sanitizers, LeakSanitizer reports what Open MPI keeps past MPI_Finalize, from
  # components it has unloaded by then (no stack to suppress by): leaks are not checked in the
  # runs under mpirun; the MPI-free tests of parallel/ in lsma_tests still check them.
  set(mpi_test_env
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  target_sources(lsma_tests PRIVATE parallel/test_partition.cpp parallel/test_local_lattice.cpp
    cli/test_partition_cli.cpp)
  add_executable(lsma_halo_tests parallel/test_halo_exchange.cpp)
  target_link_libraries(lsma_halo_tests PRIVATE lsma_lib MPI::MPI_CXX GTest::gtest)
  target_compile_definitions(lsma_halo_tests PRIVATE LSMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(np 2 3)
    add_test(NAME parallel.halo_exchange_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:lsma_halo_tests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(parallel.halo_exchange_np${np} PROPERTIES LABELS mpi TIMEOUT 30
      ENVIRONMENT "${mpi_test_env}")
  endforeach()
  # A distributed run against one process, byte for byte (parallel/distributed_run.cmake):
  # test parallel.NAME runs DECK on NP ranks with the --set options SETS; REFUSE lists the
  # refusals to check, MIN_BREAKS the fewest springs its breaks.csv must list.
  set(vtk_python)
  if(LSMA_PYTHON3 AND lsma_python_vtk EQUAL 0)
    set(vtk_python ${LSMA_PYTHON3})
  endif()
  function(lsma_distributed_test name np deck)
    cmake_parse_arguments(arg "" "MIN_BREAKS;EXIT" "SETS;REFUSE" ${ARGN})
    set(min_breaks)
    if(DEFINED arg_MIN_BREAKS)
      set(min_breaks -DMIN_BREAKS=${arg_MIN_BREAKS})
    endif()
    add_test(NAME parallel.${name}
             COMMAND ${CMAKE_COMMAND} -DLSMA=$<TARGET_FILE:lsma> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                     -DNP=${np} -DDECK=${deck} ${min_breaks} -DPYTHON=${vtk_python}
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/parallel_${name}
                     "-DSETS=${arg_SETS}" "-DREFUSE=${arg_REFUSE}" "-DEXIT=${arg_EXIT}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/parallel/distributed_run.cmake)
    set_tests_properties(parallel.${name} PROPERTIES LABELS mpi TIMEOUT 60
      ENVIRONMENT "${mpi_test_env}")
  endfunction()
  # The step-load deck, shortened to a few hundred steps, with a frame every 100 steps; on 2
  # ranks also every refusal of what does not run distributed yet.
  set(step_load_deck ${PROJECT_SOURCE_DIR}/examples/step_load/step_load.toml)
  set(step_load_sets "analysis.end_time=1.5e-4;output.vtu_interval=100")
  set(step_load_refusals
      "analysis={type = \"relaxation\"}|a relaxation analysis does not run distributed")
  if(NOT LSMA_PETSC)  # without PETSc a static deck is refused too
    list(APPEND step_load_refusals
         "analysis={type = \"static\"}|a static analysis does not run distributed")
  endif()
  lsma_distributed_test(step_load_np2 2 ${step_load_deck} SETS ${step_load_sets}
                        REFUSE ${step_load_refusals})
  lsma_distributed_test(step_load_np3 3 ${step_load_deck} SETS ${step_load_sets})
  # Mass damping: each point's dissipation is its own sum over the steps, and the ledger's
  # damping term the exact sum of the points' (dynamics/ledger_sums.hpp), so the ranks' share
  # gives one process's bits. alpha = 2e4 1/s dissipates most of the work within the run.
  lsma_distributed_test(step_load_damped_np3 3 ${step_load_deck}
                        SETS ${step_load_sets} "analysis.mass_damping=2e4")
  # The runaway guard (run/run_guard.hpp) stops both runs at the same row with the same
  # message: a point beyond 1e3 body sizes, and a velocity gone NaN. The ranks test only their
  # own points at a row; where one fails, the arrays are gathered for the guard's message.
  lsma_distributed_test(guard_far_np3 3 ${step_load_deck} EXIT 3
                        SETS ${step_load_sets} "output.csv_interval=1" "load.1.fy=1e11")
  lsma_distributed_test(guard_nan_np2 2 ${step_load_deck} EXIT 3
                        SETS ${step_load_sets} "load.1.fy=1e305")
  # The same deck loaded along its top edge (41 points of two ranks or three): the external
  # work then adds terms of several ranks in every step, whose order shows in summary.json.
  foreach(np 2 3)
    lsma_distributed_test(step_load_top_np${np} ${np} ${step_load_deck}
                          SETS ${step_load_sets} "load.1.set=\"top\"")
  endforeach()
  # Fracture: the compact tension deck as given (a crack across the specimen, about 90 springs
  # broken and 4 released, the run ended by its stop rule break_in), on 2 and 3 ranks; on 3
  # also with cst (no phi: the linear springs' ledger, with the contact's terms) and Weibull
  # strengths (drawn per spring of the whole lattice), and on 2 with the principal measure.
  set(ct_deck ${PROJECT_SOURCE_DIR}/examples/compact_tension/ct.toml)
  lsma_distributed_test(ct_np2 2 ${ct_deck} MIN_BREAKS 50)
  lsma_distributed_test(ct_np3 3 ${ct_deck} MIN_BREAKS 50)
  lsma_distributed_test(ct_damped_np2 2 ${ct_deck} MIN_BREAKS 50
                        SETS "analysis.mass_damping=300.0" "output.vtu_interval=0")
  lsma_distributed_test(ct_cst_weibull_np3 3 ${ct_deck} MIN_BREAKS 50
                        SETS "model.element=\"cst\"" "fracture.weibull_modulus=5")
  lsma_distributed_test(ct_principal_np2 2 ${ct_deck} MIN_BREAKS 50
                        SETS "fracture.measure=\"principal\"" "output.vtu_interval=0")
  # cst's principal measure reads a spring's two triangles (their rotations): a spring between
  # two ghosts has its second triangle beyond them, so this deck's ranks hold two rings of
  # ghosts (parallel/partition_report.hpp, halo_graph). 190 springs broken, 16 released.
  lsma_distributed_test(ct_cst_principal_np3 3 ${ct_deck} MIN_BREAKS 100
                        SETS "model.element=\"cst\"" "fracture.measure=\"principal\"")
  # Softening (the fracture-energy law): the compact tension deck of the mesh study, whose
  # concrete triangles grow in damage in most steps once the crack starts, to 1 ms (its first
  # 11 700 steps: 56 springs released); rank 0's shadow is stepped in each of those steps. On 3
  # ranks also with fib Model Code 2010's rate law (the ghosts' velocities at the start of the
  # step go along in the exchange, the shadow's pass reads the gathered ones), and on 2 with
  # brittle steel (critical strain 2e-5: 47 steel springs break while the concrete softens;
  # every rank restarts Beeman's history where any spring broke).
  set(ct_fe_deck ${PROJECT_SOURCE_DIR}/examples/compact_tension/ct_fracture_energy.toml)
  set(ct_fe_sets "analysis.end_time=1.0e-3")
  lsma_distributed_test(ct_softening_np2 2 ${ct_fe_deck} MIN_BREAKS 50
                        SETS ${ct_fe_sets} "output.vtu_interval=4000")
  lsma_distributed_test(ct_softening_np3 3 ${ct_fe_deck} MIN_BREAKS 50
                        SETS ${ct_fe_sets} "output.vtu_interval=0")
  lsma_distributed_test(ct_softening_rate_np3 3 ${ct_fe_deck} MIN_BREAKS 50
                        SETS ${ct_fe_sets} "output.vtu_interval=0"
                             "material.1.rate_law=\"fib_mc2010\"")
  lsma_distributed_test(ct_softening_brittle_steel_np2 2 ${ct_fe_deck} MIN_BREAKS 100
                        SETS ${ct_fe_sets} "output.vtu_interval=0"
                             "material.2.critical_strain=2e-5")
  # cst with the principal measure: the log's strain of a released spring reads both its
  # triangles, so damage steps take the whole shadow path (gathered positions) there.
  lsma_distributed_test(ct_softening_cst_principal_np3 3 ${ct_fe_deck} MIN_BREAKS 50
                        SETS ${ct_fe_sets} "output.vtu_interval=0" "model.element=\"cst\""
                             "fracture.measure=\"principal\"")
  # Restart across rank counts (parallel/distributed_resume.cmake): a checkpoint written on 2
  # ranks (the bytes of one process's) resumed on 1 and on 3 to the uninterrupted one-process
  # run's files. The step-load deck loaded along its top edge by a traction (loaded DOFs on
  # every rank, the end points' loads half the others'), checkpointed at a step without a row
  # (the lean integrator's velocities are not current there), and the continuations a folder
  # or deck refuses; the compact tension deck
  # checkpointed in the middle of its crack (broken springs and contacts before, more breaks
  # after; a driven DOF's reactions).
  function(lsma_resume_test name deck)
    cmake_parse_arguments(arg "REFUSE" "SHORT;INTERVAL;CHECKPOINT_STEP;MIN_BREAKS" "SETS" ${ARGN})
    set(min_breaks)
    if(DEFINED arg_MIN_BREAKS)
      set(min_breaks -DMIN_BREAKS=${arg_MIN_BREAKS})
    endif()
    add_test(NAME parallel.${name}
             COMMAND ${CMAKE_COMMAND} -DLSMA=$<TARGET_FILE:lsma> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                     -DDECK=${deck} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/parallel_${name}
                     "-DSETS=${arg_SETS}" -DSHORT=${arg_SHORT} -DINTERVAL=${arg_INTERVAL}
                     -DCHECKPOINT_STEP=${arg_CHECKPOINT_STEP} -DNP_WRITE=2 "-DNP_RESUME=1;3"
                     ${min_breaks} -DREFUSE=${arg_REFUSE} -DPYTHON=${vtk_python}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/parallel/distributed_resume.cmake)
    set_tests_properties(parallel.${name} PROPERTIES LABELS mpi TIMEOUT 90
      ENVIRONMENT "${mpi_test_env}")
  endfunction()
  lsma_resume_test(step_load_resume ${step_load_deck}
                   SETS ${step_load_sets}
                        "load.1={set = \"top\", type = \"traction\", ty = 5e5, time = {kind = \"step\", t0 = 0.0}}"
                   SHORT 1.0e-4 INTERVAL 137 CHECKPOINT_STEP 137 REFUSE)
  # With mass damping: the points' dissipation travels in the checkpoint per point (records
  # dynamics.damping_dissipation.*), gathered from 2 ranks and cut again for 1 and 3.
  lsma_resume_test(step_load_damped_resume ${step_load_deck}
                   SETS ${step_load_sets} "analysis.mass_damping=2e4"
                   SHORT 1.0e-4 INTERVAL 137 CHECKPOINT_STEP 137)
  lsma_resume_test(ct_resume ${ct_deck} SHORT 1.37e-4 INTERVAL 730 CHECKPOINT_STEP 1460
                   MIN_BREAKS 50)
  # Softening: the checkpoint taken after the crack started (29 springs released, a process
  # zone of damaged triangles; the histories below the onset gathered from the ranks), more
  # releases after it.
  lsma_resume_test(ct_softening_resume ${ct_fe_deck}
                   SETS "analysis.end_time=1.0e-3" "output.vtu_interval=2000"
                   SHORT 6.0e-4 INTERVAL 3000 CHECKPOINT_STEP 6000 MIN_BREAKS 50)
  # Rigid walls (bc/rigid_wall.hpp, "Distributed"): the disc between platens (a held platen
  # and a driven one, both with friction; the disc cracks), on 3 ranks, and with the top
  # platen free (a mass on a ground spring, thrown at the disc) on 2; the walls' motion,
  # forces, contact energy, friction and work in every row, their probes and summary.json's
  # "walls" block as one process's. Continued across rank counts from a checkpoint taken
  # while the disc cracks.
  set(disc_deck ${PROJECT_SOURCE_DIR}/examples/brazilian_disc/disc_platens.toml)
  set(disc_sets "analysis.end_time=60e-6;output.vtu_interval=800")
  lsma_distributed_test(disc_platens_np3 3 ${disc_deck} MIN_BREAKS 100 SETS ${disc_sets})
  lsma_distributed_test(disc_free_wall_np2 2 ${disc_deck} MIN_BREAKS 100 SETS ${disc_sets}
    "wall=[{name = \"bottom_platen\", point = [0.0, -0.05], normal = [0.0, 1.0], friction = 0.1}, {name = \"top_platen\", point = [0.0, 0.05], normal = [0.0, -1.0], friction = 0.2, mass = 0.05, ground_stiffness = 1e5, initial_velocity = [0.0, -2.0]}]")
  lsma_resume_test(disc_platens_resume ${disc_deck} SETS ${disc_sets}
                   SHORT 30e-6 INTERVAL 300 CHECKPOINT_STEP 600 MIN_BREAKS 100)
  # SIGTERM and SIGINT sent to the ranks (parallel/distributed_interrupt.sh): the run ends at
  # its next row with a checkpoint, every rank exits with 128 + the signal, and the folder
  # continued on 3 ranks gives one process's files; the step-load deck, and the compact
  # tension deck interrupted as its crack runs.
  find_program(LSMA_BASH bash)
  foreach(case "step_load_interrupt_term;${step_load_deck};TERM;50;output.csv_interval=5"
               "ct_interrupt_int;${ct_deck};INT;150;output.csv_interval=10")
    list(GET case 0 name)
    list(GET case 1 deck)
    list(GET case 2 signal)
    list(GET case 3 rows)
    list(GET case 4 sets)
    add_test(NAME parallel.${name}
             COMMAND ${LSMA_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/parallel/distributed_interrupt.sh
                     $<TARGET_FILE:lsma> ${MPIEXEC_EXECUTABLE} ${deck}
                     ${CMAKE_CURRENT_BINARY_DIR}/parallel_${name} ${signal} ${rows}
                     output.vtu_interval=0 ${sets})
    set_tests_properties(parallel.${name} PROPERTIES LABELS mpi TIMEOUT 90
      ENVIRONMENT "${mpi_test_env}")
  endforeach()
  # The P-wave deck: a tabulated displacement history drives one end (the work of driven DOFs
  # on every rank), a row every step, a strip cut across by every partition.
  lsma_distributed_test(wave_p_np3 3 ${PROJECT_SOURCE_DIR}/examples/waves/wave_p.toml
                        SETS "output.vtu=false")
  # The static solves with PETSc against one process (parallel/static_solve.py): the
  # cantilever (400 x 4 points, slender: the hard case for CG) and the Gmsh plate with a hole,
  # each PETSc solver, -np 2 and one -np 3; displacements and rotations to 1e-9 relative.
  if(LSMA_PETSC AND LSMA_PYTHON3)
    set(static_decks cantilever=${PROJECT_SOURCE_DIR}/examples/cantilever/cantilever.toml
                     plate_hole=${PROJECT_SOURCE_DIR}/examples/plate_hole/plate_hole.toml)
    foreach(case cantilever:2:cg_amg cantilever:2:direct plate_hole:2:cg_amg plate_hole:2:direct
                 cantilever:3:direct plate_hole:3:cg_amg)
      string(REPLACE ":" ";" parts "${case}")
      list(GET parts 0 name)
      list(GET parts 1 np)
      list(GET parts 2 solver)
      foreach(d IN LISTS static_decks)
        if(d MATCHES "^${name}=(.*)$")
          set(deck "${CMAKE_MATCH_1}")
        endif()
      endforeach()
      set(extra)
      if(name STREQUAL "cantilever" AND np EQUAL 2 AND solver STREQUAL "cg_amg")
        set(extra --refusals)  # a bad distributed_solver, a nonlinear deck under mpirun
      endif()
      add_test(NAME parallel.static_${name}_${solver}_np${np}
               COMMAND ${LSMA_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/parallel/static_solve.py
                       $<TARGET_FILE:lsma> ${MPIEXEC_EXECUTABLE} ${np} ${deck}
                       ${CMAKE_CURRENT_BINARY_DIR}/parallel_static_${name}_${solver}_np${np}
                       ${solver} ${extra})
      set_tests_properties(parallel.static_${name}_${solver}_np${np} PROPERTIES LABELS mpi
        TIMEOUT 60 ENVIRONMENT "${mpi_test_env}")
    endforeach()
  endif()
endif()
