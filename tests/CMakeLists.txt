# Test helpers.
#   fedem_add_mpi_test(NAME n SOURCES a.cpp ... NP 1 2 3 [TIMEOUT s])
# builds one GoogleTest binary linked to libfedem and registers it at every rank count (ranks
# beyond the 2 cores run oversubscribed; fine for correctness, meaningless for timing).
add_library(fedem_gtest_main STATIC mpi_gtest_main.cpp)
target_link_libraries(fedem_gtest_main PUBLIC libfedem GTest::gtest)

set(FEDEM_MPIEXEC ${MPIEXEC_EXECUTABLE})
# The Python with h5py, numpy and matplotlib (Debian's, /usr/bin), for the scripts that read HDF5
# or plot; without it plain python3 (those tests then fail or skip, as each says).
find_program(FEDEM_H5PY_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FEDEM_H5PY_PYTHON)
  set(FEDEM_H5PY_PYTHON python3)
endif()
#   PARALLEL_FILTER: a gtest filter for the runs at np > 1 (tests that check a rank-invariant
#   result need run once; the rank-invariance tests at every np). SERIAL_FILTER: one for the run
#   at np = 1 (a test comparing np ranks against one rank compares nothing there).
function(fedem_add_mpi_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT;PARALLEL_FILTER;SERIAL_FILTER" "SOURCES;NP" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE fedem_gtest_main)
  foreach(np ${T_NP})
    set(filter)
    if(T_PARALLEL_FILTER AND np GREATER 1)
      set(filter --gtest_filter=${T_PARALLEL_FILTER})
    elseif(T_SERIAL_FILTER AND np EQUAL 1)
      set(filter --gtest_filter=${T_SERIAL_FILTER})
    endif()
    add_test(NAME ${T_NAME}_np${np}
             COMMAND ${FEDEM_MPIEXEC} --oversubscribe -np ${np} $<TARGET_FILE:${T_NAME}> ${filter})
    set_tests_properties(${T_NAME}_np${np} PROPERTIES TIMEOUT ${T_TIMEOUT} PROCESSORS ${np}
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endfunction()

#   fedem_add_cli_test(NAME n NP k ARGS ... [REGEX r...] [SUMMARY file expression]... [TIMEOUT s]
#                      [WORKDIR dir])
# runs the real fedem program through tests/cli/expect_success.sh: it must exit 0, print a line
# matching every REGEX and satisfy every SUMMARY expression (Python, on summary.json's keys). It
# runs in the source tree's root, or in WORKDIR.
function(fedem_add_cli_test)
  cmake_parse_arguments(T "" "NAME;NP;TIMEOUT;WORKDIR" "ARGS;REGEX;SUMMARY" ${ARGN})
  if(NOT T_WORKDIR)
    set(T_WORKDIR ${CMAKE_SOURCE_DIR})
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  set(checks "")
  foreach(r ${T_REGEX})
    list(APPEND checks -e "${r}")
  endforeach()
  list(LENGTH T_SUMMARY n)
  if(n GREATER 0)
    math(EXPR last "${n} - 1")
    foreach(k RANGE 0 ${last} 2)
      math(EXPR k1 "${k} + 1")
      list(GET T_SUMMARY ${k} file)
      list(GET T_SUMMARY ${k1} expression)
      list(APPEND checks -s ${file} "${expression}")
    endforeach()
  endif()
  add_test(NAME ${T_NAME}
           COMMAND ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/cli/expect_success.sh ${checks} --
                   ${FEDEM_MPIEXEC} --oversubscribe -np ${T_NP} $<TARGET_FILE:fedem> ${T_ARGS}
           WORKING_DIRECTORY ${T_WORKDIR})
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_NP}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endfunction()

# The layers of src/: no file includes a header of an upper layer (tools/check_layers.sh; the build
# refuses the same through each layer's include path).
add_test(NAME layers_include_check COMMAND ${CMAKE_SOURCE_DIR}/tools/check_layers.sh)
set_tests_properties(layers_include_check PROPERTIES TIMEOUT 30)

add_subdirectory(mpi)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(checkpoint)

add_test(NAME dem_bed_rank_invariance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/rank_invariance.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC}
                 ${CMAKE_CURRENT_BINARY_DIR}/rank_invariance 1 2 3 --
                 -dem_particles_file ${CMAKE_CURRENT_SOURCE_DIR}/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3
                 -dem_steps 2000 -dem_dt 2e-5 -dem_balance_every 2 -dem_balance_tol 1.0)
set_tests_properties(dem_bed_rank_invariance PROPERTIES TIMEOUT 120 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# Bad input: a clear one-line message, non-zero exit on every rank (never a hang: the TIMEOUT
# catches one), and no output written.
#   fedem_add_error_test(NAME n NP k REGEX r [ENV VAR=value...] ARGS ...)
function(fedem_add_error_test)
  cmake_parse_arguments(T "" "NAME;NP;REGEX" "ARGS;ENV" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/bad_input/${T_NAME})
  # An options file stays the first argument; the test's own -out_dir comes before the test's
  # options so that a test may override it.
  set(deck "")
  list(GET T_ARGS 0 first)
  if(NOT first MATCHES "^-")
    set(deck ${first})
    list(REMOVE_AT T_ARGS 0)
  endif()
  add_test(NAME bad_input_${T_NAME}
           COMMAND ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/cli/expect_error.sh "${T_REGEX}" ${out}
                   ${FEDEM_MPIEXEC} --oversubscribe -np ${T_NP} $<TARGET_FILE:fedem> ${deck} -out_dir ${out} ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(bad_input_${T_NAME} PROPERTIES TIMEOUT 30 PROCESSORS ${T_NP}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;${T_ENV}")
endfunction()

set(bad ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
set(bed -dem_particles_file ${CMAKE_CURRENT_SOURCE_DIR}/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3 -dem_steps 10)
fedem_add_error_test(NAME missing_options_file NP 2 REGEX "cannot read options file 'no/such.opts'"
                     ARGS no/such.opts)
fedem_add_error_test(NAME bad_options_file_value NP 2 REGEX "option -dem_damping: 'lots' is not a real number"
                     ARGS ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/bad_value.opts)
fedem_add_error_test(NAME missing_particle_file NP 2 REGEX "cannot open particle file '.*nothere.txt'"
                     ARGS -dem_particles_file ${bad}/nothere.txt)
fedem_add_error_test(NAME no_particle_file_given NP 1 REGEX "give -dem_particles_file" ARGS -dem_steps 1)
fedem_add_error_test(NAME not_a_number NP 2 REGEX "not_a_number.txt:3: 'abc 0.005' is not a number"
                     ARGS -dem_particles_file ${bad}/not_a_number.txt)
fedem_add_error_test(NAME wrong_columns NP 1 REGEX "three_columns.txt:1: 3 numbers, expected 4"
                     ARGS -dem_particles_file ${bad}/three_columns.txt)
fedem_add_error_test(NAME negative_radius NP 2 REGEX "negative_radius.txt:2: radius .* must be positive"
                     ARGS -dem_particles_file ${bad}/negative_radius.txt)
fedem_add_error_test(NAME duplicate_id NP 2 REGEX "duplicate_id.txt:3: particle id 7 appears twice"
                     ARGS -dem_particles_file ${bad}/duplicate_id.txt)
fedem_add_error_test(NAME empty_file NP 1 REGEX "holds no particles" ARGS -dem_particles_file ${bad}/empty.txt)
fedem_add_error_test(NAME particle_outside_box NP 2 REGEX "particle 2 at \\(2, 0.1, 0.1\\) is outside the box"
                     ARGS -dem_particles_file ${bad}/outside_box.txt)
fedem_add_error_test(NAME misspelled_option NP 2 REGEX "unknown option -dem_yung 3e7 \\(did you mean -dem_young\\?\\)"
                     ARGS ${bed} -dem_yung 3e7)
fedem_add_error_test(NAME unknown_option NP 1 REGEX "unknown option -nonsense_flag"
                     ARGS ${bed} -nonsense_flag)
fedem_add_error_test(NAME value_out_of_range NP 2 REGEX "-dem_damping must be in .0, 1.; it is 1.5$"
                     ARGS ${bed} -dem_damping 1.5)
fedem_add_error_test(NAME not_a_whole_number NP 2 REGEX "option -dem_steps needs a whole number"
                     ARGS ${bed} -dem_steps 2.5)
fedem_add_error_test(NAME unknown_study NP 1 REGEX "option -study: 'footing2' is not one of dem"
                     ARGS ${bed} -study footing2)
fedem_add_error_test(NAME bad_box NP 1 REGEX "-dem_box: each upper bound must exceed its lower bound"
                     ARGS ${bed} -dem_box 0,0.15,0.3,0,0,0.3)
fedem_add_error_test(NAME too_many_ranks NP 3 REGEX "too many ranks: 3 slabs .* run with at most 2 ranks"
                     ARGS -dem_particles_file ${bad}/tiny.txt -dem_box 0,0.02,0,0.03,0,0.03)
fedem_add_error_test(NAME particle_jumps_a_slab NP 2 REGEX "particle 1 moved 0.2.* m since the last neighbour rebuild, more than a slab"
                     ARGS -dem_particles_file ${bad}/too_fast.txt -dem_dt 2e-5 -dem_steps 5)
fedem_add_error_test(NAME unwritable_out_dir NP 2 REGEX "cannot create output directory '.*empty.txt/out'"
                     ARGS ${bed} -out_dir ${bad}/empty.txt/out)

# Options a study reads for another study's sake and does not use are refused, naming the option,
# not read and ignored.
set(footing_deck ${CMAKE_SOURCE_DIR}/inputs/footing-demo.opts)
set(pack_deck ${CMAKE_SOURCE_DIR}/inputs/pack-demo.opts)
fedem_add_error_test(NAME footing_refuses_particles_file NP 2
                     REGEX "^fedem: option -dem_particles_file does not apply to -study footing"
                     ARGS ${footing_deck} -dem_particles_file x)
fedem_add_error_test(NAME footing_refuses_particles_max NP 1
                     REGEX "^fedem: option -dem_particles_max does not apply to -study footing"
                     ARGS ${footing_deck} -dem_particles_max 100)
fedem_add_error_test(NAME footing_refuses_export_file NP 1
                     REGEX "^fedem: option -dem_export_file does not apply to -study footing"
                     ARGS ${footing_deck} -dem_export_file x.txt)
fedem_add_error_test(NAME pack_refuses_particles_file NP 2
                     REGEX "^fedem: option -dem_particles_file does not apply to -study pack"
                     ARGS ${pack_deck} -dem_particles_file x)
fedem_add_error_test(NAME pack_refuses_particles_max NP 1
                     REGEX "^fedem: option -dem_particles_max does not apply to -study pack"
                     ARGS ${pack_deck} -dem_particles_max 100)
fedem_add_error_test(NAME dem_refuses_pack_options NP 2
                     REGEX "^fedem: option -pack_porosity does not apply to -study dem"
                     ARGS ${bed} -pack_porosity 0.4)

# A failure on one rank inside collective HDF5 output (io/hdf5_file.hpp's test hook) ends the run
# on every rank within seconds, never a hang: a write that fails on rank 1 (a full disk) is one
# collective error naming the rank (and the temporary file is removed); a local error on rank 1
# while a file is open ends in that rank's message and MPI_Abort. Both hung before (the rank with
# the error waited in the collective H5Fclose of the file's destructor).
fedem_add_error_test(NAME io_write_fails_on_one_rank NP 2 ENV FEDEM_TEST_IO_FAILURE=1:write
                     REGEX "^fedem: HDF5: writing dataset 'options' of '.*/ckpt_000000005.h5' failed on rank 1$"
                     ARGS ${bed} -checkpoint_every 5)
fedem_add_error_test(NAME io_local_error_while_writing NP 2 ENV FEDEM_TEST_IO_FAILURE=1:throw
                     REGEX "^\\[rank 1\\] fedem: test hook FEDEM_TEST_IO_FAILURE: a local error while '.*/particles_000000010.h5.tmp' is open$"
                     ARGS ${bed})

# Bad coupling input.
set(heap_deck ${CMAKE_SOURCE_DIR}/inputs/heap-on-geogrid.opts)
fedem_add_error_test(NAME facet_motion_choice NP 2 REGEX "option -iface_facet_motion: 'wobbly' is not one of velocity, fixed"
                     ARGS ${heap_deck} -iface_facet_motion wobbly)
fedem_add_error_test(NAME fe_step_unstable NP 2 REGEX "multiple time stepping: the FE step n x dt_DE = 10 x .* cannot be stable"
                     ARGS ${heap_deck} -dem_particles_file ${CMAKE_SOURCE_DIR}/inputs/data/heap_cloud.txt -fe_mass_scaling none)

# The front door works: -help lists the options with their units, under the version that
# CMake's project() states (src/fedem_version.hpp.in); fedem alone prints its usage and the decks.
fedem_add_cli_test(NAME fedem_help ARGS -help TIMEOUT 30
                   REGEX "^fedem ${PROJECT_VERSION}: coupled finite-discrete element"
                         "-dem_young <3\\.8e\\+07 : 3\\.8e\\+07>: Particle contact modulus E of Eq\\. 5 \\(Pa\\)"
                         "-fe_grid_young <1\\.4e\\+09")
fedem_add_cli_test(NAME fedem_no_arguments TIMEOUT 30
                   REGEX "^Usage: mpirun -np K fedem FILE.opts" "^  inputs/demo.opts$" "^  inputs/heap-on-geogrid.opts$"
                         "^      A heap of 2,000 sand particles")

# Two particles apart: the unbalanced-force ratio has no contact force to compare with, and the
# progress line says so (it printed "inf").
fedem_add_cli_test(NAME dem_no_contacts_unbalanced TIMEOUT 30
                   ARGS -dem_particles_file ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/tiny.txt -dem_box 0,0.03,0,0.03,0,0.03
                        -dem_steps 10 -out_dir ${CMAKE_CURRENT_BINARY_DIR}/no_contacts
                   REGEX "^\\[dem\\] step 10/10 .* unbalanced force = none \\(no contact forces\\)  ")

# Non-finite state and overlaps beyond a radius: a one-line error naming the step, the particle and
# a hint, on every rank:
#  - FEDEM_TEST_NAN_VELOCITY=<id>:<step> (a test hook in the DEM step) makes particle <id>'s
#    velocity NaN in that step;
#  - -dem_dt 1e-4 is 13 times the bed's P-wave step (7.5e-6 s): two particles overlap by more
#    than the smaller radius within the first steps (at 1e-3 they jump further than a slab in one
#    step instead, which is its own error).
foreach(np 1 2)
  fedem_add_error_test(NAME particle_velocity_nan_np${np} NP ${np} ENV FEDEM_TEST_NAN_VELOCITY=17:6
                       REGEX "^fedem: step 6: particle 17 has a velocity that is not finite .*-dem_dt"
                       ARGS ${bed})
  fedem_add_error_test(NAME overlap_beyond_radius_np${np} NP ${np}
                       REGEX "^fedem: step [0-9]+: particles [0-9]+ and [0-9]+ overlap by .* m, more than the smaller radius.*-dem_dt"
                       ARGS ${bed} -dem_dt 1e-4 -dem_steps 50)
endforeach()
add_subdirectory(measure)
add_subdirectory(pack)
add_subdirectory(footing)
add_subdirectory(shear)

# The deck fuzzer's quick subset (tools/fuzz_decks.py --quick: 11 of its 376 cases, one or two of
# each kind): every bad run refused within 30 s at np 2 with a "fedem:" line and no output.
add_test(NAME fuzz_decks_quick
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_SOURCE_DIR}/tools/fuzz_decks.py --quick --fedem $<TARGET_FILE:fedem>)
set_tests_properties(fuzz_decks_quick PROPERTIES TIMEOUT 240 PROCESSORS 2)
