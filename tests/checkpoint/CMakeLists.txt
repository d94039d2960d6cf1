# Checkpoint and restart.
# The file layer and the DEM state, in-process at np = 1, 2, 3:
fedem_add_mpi_test(NAME checkpoint_file SOURCES test_checkpoint_file.cpp NP 1 2 3 TIMEOUT 60)
fedem_add_mpi_test(NAME checkpoint_dem_restore SOURCES test_dem_restore.cpp NP 1 2 3 TIMEOUT 120)
target_compile_definitions(checkpoint_dem_restore PRIVATE FEDEM_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
# A coupled run's whole state held in memory (app/held_state.hpp), put back later in the same run
# and read back from a checkpoint's group: the run goes on bitwise from it.
fedem_add_mpi_test(NAME held_state_restore SOURCES test_held_state.cpp NP 1 2 3 TIMEOUT 120)

# The real program on the 4,000-particle bed (the deck of dem_bed_rank_invariance): the
# reference runs at np = 1 and 2 are fixtures; restarts at np = 1, 2, 3, a SIGKILL while
# writing, a SIGTERM, and bad checkpoints resume from them or are rejected.
set(ck_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ck_deck -dem_particles_file ${CMAKE_SOURCE_DIR}/tests/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3
            -dem_steps 2000 -dem_dt 2e-5 -dem_balance_every 2 -dem_balance_tol 1.0)
set(ck_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set(ck_run $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ck_work})

#   ck_test(NAME n SCRIPT s PROCESSORS p [SETUP fixture] [REQUIRES fixtures...] ARGS ...)
function(ck_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;PROCESSORS;SETUP" "REQUIRES;ARGS" ${ARGN})
  add_test(NAME ${T_NAME} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${T_SCRIPT} ${T_ARGS})
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT 120 PROCESSORS ${T_PROCESSORS} ENVIRONMENT "${ck_env}")
  if(T_SETUP)
    set_tests_properties(${T_NAME} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
  if(T_REQUIRES)
    set_tests_properties(${T_NAME} PROPERTIES FIXTURES_REQUIRED "${T_REQUIRES}")
  endif()
endfunction()

foreach(np 1 2)
  ck_test(NAME checkpoint_reference_np${np} SCRIPT reference.sh PROCESSORS ${np} SETUP ck_np${np}
          ARGS ${ck_run} ${np} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})
endforeach()
foreach(pair 1:1 2:2 2:1 2:3)
  string(REPLACE ":" ";" p ${pair})
  list(GET p 0 from)
  list(GET p 1 to)
  ck_test(NAME checkpoint_restart_np${to}_from_np${from} SCRIPT restart.sh PROCESSORS 2 REQUIRES ck_np${from}
          ARGS ${ck_run} ${from} ${to} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})
endforeach()
ck_test(NAME checkpoint_sigkill_while_writing SCRIPT sigkill.sh PROCESSORS 2 REQUIRES ck_np2
        ARGS ${ck_run} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})
ck_test(NAME checkpoint_sigterm_resumes SCRIPT sigterm.sh PROCESSORS 2 REQUIRES ck_np2
        ARGS ${ck_run} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})
# A checkpoint of the loop before the stages (no stage position) resumes all the same.
ck_test(NAME checkpoint_old_format_resumes SCRIPT old_format.sh PROCESSORS 2 REQUIRES ck_np2
        ARGS ${ck_run} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})
ck_test(NAME checkpoint_xdmf_after_restart SCRIPT xdmf_resume.sh PROCESSORS 2
        ARGS ${ck_run} dem particles -- ${ck_deck})
ck_test(NAME checkpoint_damaged_copies SCRIPT make_damaged.sh PROCESSORS 1 SETUP ck_damaged REQUIRES ck_np2
        ARGS ${ck_work} ${FEDEM_H5PY_PYTHON})

# Rejected restarts: one line naming the file and what is wrong, non-zero exit on every rank,
# nothing written (tests/cli/expect_error.sh, as for the other bad_input_* tests).
#   ck_error_test(NAME n NP k REGEX r [REQUIRES fixture] ARGS ...)
function(ck_error_test)
  cmake_parse_arguments(T "" "NAME;NP;REGEX;REQUIRES" "ARGS" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/bad_input/${T_NAME})
  add_test(NAME bad_input_restart_${T_NAME}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../cli/expect_error.sh "${T_REGEX}" ${out} ${FEDEM_MPIEXEC}
                   --oversubscribe -np ${T_NP} $<TARGET_FILE:fedem> ${ck_deck} -out_dir ${out} ${T_ARGS})
  set_tests_properties(bad_input_restart_${T_NAME} PROPERTIES TIMEOUT 30 PROCESSORS ${T_NP} ENVIRONMENT "${ck_env}")
  if(T_REQUIRES)
    set_tests_properties(bad_input_restart_${T_NAME} PROPERTIES FIXTURES_REQUIRED ${T_REQUIRES})
  endif()
endfunction()
set(ck_bad ${ck_work}/damaged)
set(ck_1000 ${ck_work}/np2/full/checkpoints/ckpt_000001000.h5)
ck_error_test(NAME missing_file NP 2 REGEX "^fedem: checkpoint '.*/nothere.h5' does not exist$"
              ARGS -restart ${ck_work}/nothere.h5)
ck_error_test(NAME no_checkpoint_in_dir NP 2
              REGEX "^fedem: no checkpoint \\(ckpt_<step>.h5\\) in directory '.*tests/data/bad' \\(-restart\\)$"
              ARGS -restart ${CMAKE_SOURCE_DIR}/tests/data/bad)
ck_error_test(NAME not_hdf5 NP 1 REGEX "^fedem: checkpoint '.*bed_4k.txt' is not an HDF5 file"
              ARGS -restart ${CMAKE_SOURCE_DIR}/tests/data/bed_4k.txt)
ck_error_test(NAME truncated NP 2 REQUIRES ck_damaged
              REGEX "^fedem: checkpoint '.*/truncated.h5' is truncated: [0-9]+ of its [0-9]+ bytes$"
              ARGS -restart ${ck_bad}/truncated.h5)
ck_error_test(NAME corrupt NP 3 REQUIRES ck_damaged
              REGEX "^fedem: checkpoint '.*/garbage.h5' is corrupt: dataset 'dem/[a-z_]+' fails its checksum$"
              ARGS -restart ${ck_bad}/garbage.h5)
ck_error_test(NAME wrong_version NP 2 REQUIRES ck_damaged
              REGEX "^fedem: checkpoint '.*/version.h5' has format version 99; this fedem reads version 2$"
              ARGS -restart ${ck_bad}/version.h5)
ck_error_test(NAME physics_changed NP 2 REQUIRES ck_np2
              REGEX "^fedem: options differ from checkpoint '.*ckpt_000001000.h5': -dem_friction: 0.5 now, not set in the checkpoint \\(give -restart_allow_changes to run with them\\)$"
              ARGS -restart ${ck_1000} -dem_friction 0.5)
ck_error_test(NAME beyond_last_step NP 1 REQUIRES ck_np2
              REGEX "^fedem: checkpoint '.*ckpt_000001000.h5' is at step 1000, beyond the run's last step 500"
              ARGS -restart ${ck_1000} -dem_steps 500)
# ... unless the user allows it: then warnings, and the run goes on.
add_test(NAME checkpoint_restart_allow_changes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../cli/expect_success.sh
                 -e "^\\[checkpoint\\] warning: option -dem_friction: 0.5 now, not set in the checkpoint '.*' \\(-restart_allow_changes\\)$"
                 -- ${FEDEM_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:fedem> ${ck_deck}
                 -out_dir ${CMAKE_CURRENT_BINARY_DIR}/allow_changes -restart ${ck_1000} -dem_friction 0.5
                 -restart_allow_changes -dem_steps 1020)
set_tests_properties(checkpoint_restart_allow_changes PROPERTIES TIMEOUT 60 PROCESSORS 2 ENVIRONMENT "${ck_env}"
                     FIXTURES_REQUIRED ck_np2)
# The slab balancing may change at a restart, without -restart_allow_changes: the same bits.
ck_test(NAME checkpoint_restart_balance_may_change SCRIPT balance_change.sh PROCESSORS 2 REQUIRES ck_np2
        ARGS ${ck_run} ${FEDEM_H5PY_PYTHON} -- ${ck_deck})

# A coupled run: the heap deck's grains landing on the strip, checkpointed
# half-way through an FE interval and resumed at the same or another rank count: bitwise the same
# run (the DEM, the facet reductions and the FE assembly are all rank-count independent).
set(coupled_deck ${CMAKE_SOURCE_DIR}/inputs/heap-on-geogrid.opts -dem_particles_file
                 ${CMAKE_SOURCE_DIR}/tests/data/heap_landing.txt -dem_steps 2000 -dem_output_every 0 -fe_output 0)
foreach(pair 1:1 2:2 2:1 2:3)
  string(REPLACE ":" ";" p ${pair})
  list(GET p 0 from)
  list(GET p 1 to)
  ck_test(NAME checkpoint_coupled_np${to}_from_np${from} SCRIPT coupled_restart.sh PROCESSORS 2
          ARGS $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ck_work} ${from} ${to} -- ${coupled_deck})
endforeach()
# The particle and geogrid XDMF series of a coupled run resumed into its own directory.
ck_test(NAME checkpoint_coupled_xdmf_after_restart SCRIPT xdmf_resume.sh PROCESSORS 2
        ARGS $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ck_work} heap "particles geogrid" -- ${coupled_deck}
             -fe_output 1)
# The same with Underwood's adaptive FE damping: its estimate, the check schedule and the force
# the next estimate compares with are in the file (without them the resumed run differs). Step
# 1005 is 5 DE steps after the 100th FE step, the one before a damping update: that force is in use.
foreach(pair 2:2 2:1)
  string(REPLACE ":" ";" p ${pair})
  list(GET p 0 from)
  list(GET p 1 to)
  ck_test(NAME checkpoint_coupled_adaptive_np${to}_from_np${from} SCRIPT coupled_restart.sh PROCESSORS 2
          ARGS $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ck_work}/adaptive ${from} ${to} -- ${coupled_deck}
               -fe_damping_mode adaptive)
  set_tests_properties(checkpoint_coupled_adaptive_np${to}_from_np${from} PROPERTIES
                       ENVIRONMENT "${ck_env};CK_STEP=1005")
endforeach()

# The state comparison of the restart tests cannot pass without comparing (no h5py: a failure).
add_test(NAME checkpoint_same_state_needs_h5py
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/same_state_needs_h5py.sh ${CMAKE_CURRENT_BINARY_DIR}/no_h5py)
set_tests_properties(checkpoint_same_state_needs_h5py PROPERTIES TIMEOUT 30)
