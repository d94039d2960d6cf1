# FE tests, registered at the rank counts where they mean something.
fedem_add_mpi_test(NAME fe_element SOURCES test_hex8.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME fe_mesh SOURCES test_fe_mesh.cpp NP 1 2 3 TIMEOUT 60)
fedem_add_mpi_test(NAME fe_verification SOURCES test_verification.cpp NP 1 2 TIMEOUT 120)
fedem_add_mpi_test(NAME fe_solver SOURCES test_solver.cpp NP 1 2 3 TIMEOUT 120)
# The sheet's stiffness and bending are checked once (np 1); their rank invariance at np 2 and 3
# (at np 1 it would compare one rank with one rank).
fedem_add_mpi_test(NAME fe_geogrid SOURCES test_geogrid.cpp NP 1 2 3 TIMEOUT 300
                   PARALLEL_FILTER Geogrid.SameDisplacementsAtAnyRankCount
                   SERIAL_FILTER -Geogrid.SameDisplacementsAtAnyRankCount)
# Bitwise rank-count and cell-order independence of every assembly, global sum and a relaxation run.
fedem_add_mpi_test(NAME fe_rank_invariance SOURCES test_rank_invariance.cpp NP 1 2 3 TIMEOUT 120)

# The tension deck through the real program: at np = 1 on the paper's mesh (quick), at np = 2 as
# it stands (its own 28,444-brick mesh, about 20 s), then its HDF5 + XDMF snapshot read back as
# ParaView would. "tension. converged" and not "converged": a run that stops short prints
# "NOT converged".
set(fe_deck_out ${CMAKE_CURRENT_BINARY_DIR}/deck_geogrid_tension)
fedem_add_cli_test(NAME fe_deck_geogrid_tension_paper_np1 NP 1 TIMEOUT 120 REGEX "tension. converged after"
                   ARGS inputs/geogrid-tension.opts -out_dir ${fe_deck_out}_paper -fe_grid_segment_elements 4
                        -fe_grid_width_elements 1)
fedem_add_cli_test(NAME fe_deck_geogrid_tension_np2 NP 2 TIMEOUT 240 REGEX "tension. converged after"
                   ARGS inputs/geogrid-tension.opts -out_dir ${fe_deck_out})
set_tests_properties(fe_deck_geogrid_tension_np2 PROPERTIES FIXTURES_SETUP fe_deck_output)
# The deck at the paper's mesh with the incompatible-modes brick, at np 2: it converges (exit code
# and the line both checked).
fedem_add_cli_test(NAME fe_deck_geogrid_tension_paper_im_np2 NP 2 TIMEOUT 120 REGEX "tension. converged after"
                   ARGS inputs/geogrid-tension.opts -out_dir ${fe_deck_out}_paper_im -fe_element hex8_im
                        -fe_grid_segment_elements 4 -fe_grid_width_elements 1 -fe_output 0)
# Debian's python3 has h5py (python3-h5py); another python3 first on PATH may not.
add_test(NAME fe_deck_geogrid_tension_output COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_fe_output.py
                                                     ${fe_deck_out})
set_tests_properties(fe_deck_geogrid_tension_output PROPERTIES FIXTURES_REQUIRED fe_deck_output TIMEOUT 60)

# Bad FE input through the real program: a one-line error naming the options, non-zero exit on
# every rank, no output (tests/cli/expect_error.sh).
function(fe_error_test)
  cmake_parse_arguments(T "" "NAME;NP;REGEX" "ARGS" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/bad_input/${T_NAME})
  add_test(NAME bad_input_${T_NAME}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_error.sh "${T_REGEX}" ${out}
                   ${FEDEM_MPIEXEC} --oversubscribe -np ${T_NP} $<TARGET_FILE:fedem> ${T_ARGS} -out_dir ${out}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(bad_input_${T_NAME} PROPERTIES TIMEOUT 30 PROCESSORS ${T_NP}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endfunction()
set(heap_deck ${CMAKE_SOURCE_DIR}/inputs/heap-on-geogrid.opts)
# A sheet 3 mm wider than the heap's 67 mm box (the old sheets stuck 1.5 mm through the
# y-walls).
fe_error_test(NAME fe_sheet_outside_box NP 2
              REGEX "the geogrid sheet spans y = .-0.0015, 0.0685. m, outside -dem_box .0, 0.067. m: change -fe_grid_width and -fe_grid_center or -dem_box$"
              ARGS ${heap_deck} -fe_grid_width 0.07)
# hex8_im is small-strain only.
fe_error_test(NAME fe_element_total_lagrangian NP 2
              REGEX "-fe_element hex8_im is small-strain only: use -fe_kinematics small_strain, or -fe_element hex8 for total_lagrangian$"
              ARGS inputs/geogrid-tension.opts -fe_element hex8_im -fe_kinematics total_lagrangian)
