# The measurements through the real program (-measure_* options of the plain DEM study): the files
# are the same at np = 1, 2, 3; the plotting tools and ParaView read them; bad options are one-line
# errors. The kernels' own tests are in tests/dem (dem_measure_kernels, dem_love_weber,
# dem_measure_rank_invariance).
set(env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set(measure_out ${CMAKE_CURRENT_BINARY_DIR}/rank_invariance)
# The bed, 300 steps; the footing study's box sizes where the 0.15 m bed allows (x edges of 0.05 m).
add_test(NAME measure_files_rank_invariance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/../cli/measure_rank_invariance.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC}
                 ${measure_out} ${FEDEM_H5PY_PYTHON} 1 2 3 --
                 -dem_particles_file ${CMAKE_SOURCE_DIR}/tests/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3
                 -dem_steps 300 -dem_dt 2e-5
                 -measure_fabric_at initial,final -measure_rose_bins 24 -measure_fabric_region 0,0.15,0,0.3,0,0.1
                 -measure_stress_at final -measure_stress_box 0.05,0.3,0.025 -measure_stress_profile 0.075,0.15
                 -measure_porosity_at final -measure_porosity_box 0.05,0.1,0.05 -measure_porosity_change initial,final
                 -measure_displacement initial,final -measure_network_at final)
set_tests_properties(measure_files_rank_invariance PROPERTIES TIMEOUT 180 PROCESSORS 2 ENVIRONMENT "${env}"
                     FIXTURES_SETUP measure_output)
add_test(NAME measure_plots COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.sh ${FEDEM_H5PY_PYTHON}
                                    ${CMAKE_SOURCE_DIR}/tools ${measure_out}/np1)
set_tests_properties(measure_plots PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED measure_output)
add_test(NAME measure_network_paraview COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_network_paraview.sh
                                               ${CMAKE_SOURCE_DIR}/tools ${measure_out}/np1)
set_tests_properties(measure_network_paraview PROPERTIES TIMEOUT 180 FIXTURES_REQUIRED measure_output
                     SKIP_RETURN_CODE 77)

set(bed -dem_particles_file ${CMAKE_SOURCE_DIR}/tests/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3 -dem_steps 10)
fedem_add_error_test(NAME measure_box_does_not_tile NP 2
                     REGEX "-measure_stress_box: the box edge 0.07 m does not divide the 0.15 m along x into whole boxes of the DEM box"
                     ARGS ${bed} -measure_stress_at final -measure_stress_box 0.07,0.3,0.025)
fedem_add_error_test(NAME measure_region_values NP 2 REGEX "-measure_porosity_region needs 6 values"
                     ARGS ${bed} -measure_porosity_at final -measure_porosity_region 0,0.1,0,0.3)
fedem_add_error_test(NAME measure_change_needs_two_stages NP 1
                     REGEX "-measure_porosity_change needs two different stage labels A,B"
                     ARGS ${bed} -measure_porosity_change final)
fedem_add_error_test(NAME measure_misspelled NP 2 REGEX "unknown option -measure_fabric_region2 .*did you mean -measure_fabric_region"
                     ARGS ${bed} -measure_fabric_region2 0,1,0,1,0,1)
