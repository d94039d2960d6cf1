# The multilayer gravitational packing (-study pack) on small samples through the real program
# (inputs/pack-demo.opts with a smaller box and looser settling: -pack_tolerance 0.15 instead of
# 0.05, 0.15 s of shaking instead of 0.3 s), each test 20-50 s at np 2 on an idle machine.
set(deck ${CMAKE_SOURCE_DIR}/inputs/pack-demo.opts)
set(check_export ${CMAKE_SOURCE_DIR}/tests/cli/check_export.py)
set(fast -pack_shake_time 0.15 -pack_check_every 250 -pack_tolerance 0.15)
set(env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# A 0.1 x 0.1 m box filled to 0.1 m in two layers (955 particles): the interior (one largest
# diameter from the walls, floor and top) at the target porosity 0.36 +- 0.02, an isotropic fabric
# (each diagonal within 0.02 of 1/3, the vertical the largest). Saves the packing and its particles
# for pack_reload.
set(small ${CMAKE_CURRENT_BINARY_DIR}/small)
fedem_add_cli_test(NAME pack_porosity_fabric NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${small} -dem_box 0,0.1,0,0.1,0,0.3 -pack_top_z 0.1
                        -pack_layer_thickness 0.06 ${fast} -dem_export_file ${small}/particles.txt
                   REGEX "^\\[pack\\] [0-9]+ particles, porosity"
                   SUMMARY ${small}/summary.json "abs(porosity_interior - 0.36) <= 0.02"
                           ${small}/summary.json "max(abs(fabric[0] - 1/3), abs(fabric[4] - 1/3), abs(fabric[8] - 1/3)) <= 0.02"
                           ${small}/summary.json "fabric[8] >= max(fabric[0], fabric[4])"
                           ${small}/summary.json "pack_particles > 800 and pack_trims['0']['removed'] == pack_trims['0']['above_cut']")
set_tests_properties(pack_porosity_fabric PROPERTIES FIXTURES_SETUP pack_small)

# Softer contacts while packing (-pack_young 1.9e6, a twentieth of -dem_young): the sample of
# pack_porosity_fabric again, with the same porosity and fabric in fewer steps, and its file
# carrying the run's step (check_soft.py).
set(soft ${CMAKE_CURRENT_BINARY_DIR}/soft)
fedem_add_cli_test(NAME pack_soft_contacts NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${soft} -dem_box 0,0.1,0,0.1,0,0.3 -pack_top_z 0.1
                        -pack_layer_thickness 0.06 ${fast} -pack_young 1.9e6
                   REGEX "^\\[pack\\] [0-9]+ particles, porosity")
set_tests_properties(pack_soft_contacts PROPERTIES FIXTURES_SETUP pack_soft)
add_test(NAME pack_soft_same_sample COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_soft.py ${small} ${soft})
set_tests_properties(pack_soft_same_sample PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED "pack_small;pack_soft")
# With a geogrid sheet (the footing fixture, -dem_dt 2e-5), interrupted after the sheet went in and
# resumed at np 2: the same packing bit for bit, saved with the run's step.
add_test(NAME pack_soft_resume_with_sheet
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soft_resume.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC}
                 ${CMAKE_CURRENT_BINARY_DIR}/soft_resume ${FEDEM_H5PY_PYTHON} --
                 ${CMAKE_SOURCE_DIR}/tests/footing/fixture.opts -study pack -fe_grid_top_z 0.05 -fe_grid_spacing 0.025
                 -pack_young 1.9e6)
set_tests_properties(pack_soft_resume_with_sheet PROPERTIES TIMEOUT 120 PROCESSORS 2 ENVIRONMENT "${env}")
fedem_add_error_test(NAME pack_young_stiffer NP 2
                     REGEX "^fedem: -pack_young 7.6e\\+07 Pa is stiffer than the particles' 3.8e\\+07 Pa"
                     ARGS ${deck} -dem_box 0,0.1,0,0.1,0,0.3 -pack_top_z 0.1 -pack_young 7.6e7)

# The layer tolerance: with -pack_layer_tolerance 0.3 the first of the two layers (another cloud
# falls on it) ends at 0.3, the second (the trim cuts it) at the strict 0.15, and the sample is
# still at the target porosity. A layer tolerance below the strict one is refused.
set(layer_tol ${CMAKE_CURRENT_BINARY_DIR}/layer_tolerance)
fedem_add_cli_test(NAME pack_layer_tolerance NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${layer_tol} -dem_box 0,0.1,0,0.1,0,0.3 -pack_top_z 0.1
                        -pack_layer_thickness 0.06 ${fast} -pack_layer_tolerance 0.3
                   REGEX "^\\[pack\\] step [0-9]+  layer 1 .* unbalanced [0-9.e+-]+ \\(tol 3.0e-01\\)"
                         "^\\[pack\\] step [0-9]+  layer 2 .* unbalanced [0-9.e+-]+ \\(tol 1.5e-01\\)"
                         "^\\[pack\\] step [0-9]+  final settling .* unbalanced [0-9.e+-]+ \\(tol 1.5e-01\\)"
                   SUMMARY ${layer_tol}/summary.json "abs(porosity_interior - 0.36) <= 0.02")
add_test(NAME bad_input_pack_layer_tolerance
         COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_error.sh
                 "^fedem: -pack_layer_tolerance must be >= -pack_tolerance"
                 ${CMAKE_CURRENT_BINARY_DIR}/layer_tolerance_bad ${FEDEM_MPIEXEC} --oversubscribe -np 2
                 $<TARGET_FILE:fedem> ${deck} -out_dir ${CMAKE_CURRENT_BINARY_DIR}/layer_tolerance_bad
                 -pack_layer_tolerance 0.01)
set_tests_properties(bad_input_pack_layer_tolerance PROPERTIES TIMEOUT 30 PROCESSORS 2 ENVIRONMENT "${env}")

# The saved packing reloads bitwise (a DEM run from -pack_file with zero steps), at np 1 and 3.
add_test(NAME pack_reload_bitwise
         COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/rank_invariance.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC}
                 ${CMAKE_CURRENT_BINARY_DIR}/reload 1 3 -- -study dem -pack_file ${small}/packing.h5 -dem_steps 0
                 -dem_box 0,0.1,0,0.1,0,0.3 -dem_walls x0,x1,y0,y1,z0)
set_tests_properties(pack_reload_bitwise PROPERTIES TIMEOUT 60 PROCESSORS 2 FIXTURES_REQUIRED pack_small
                     ENVIRONMENT "${env};REFERENCE=${small}/particles.txt")

# A geogrid level placed the paper's way (-pack_sheet_placement cut): a 76 x 76 mm sheet of 3 x 3
# ribs at z = 0.04 m in a 0.08 x 0.08 m box. The trim removes exactly the particles reaching above
# the sheet's bottom face (counted before the removal; the rest stay), the next layer rests on the
# grid (facet contacts), and no later particle goes deeper than one largest diameter (14.2 mm)
# under the sheet: the 34 mm apertures let grains into the pockets of the surface below, not
# through the sample.
set(grid ${CMAKE_CURRENT_BINARY_DIR}/geogrid)
fedem_add_cli_test(NAME pack_geogrid_level NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${grid} -dem_box 0,0.08,0,0.08,0,0.3 -pack_top_z 0.08
                        -pack_layer_thickness 0.06 ${fast} -pack_sheet_placement cut -fe_grid_layers 1 -fe_grid_top_z 0.04
                        -fe_grid_length 0.076 -fe_grid_width 0.076 -fe_grid_center 0.04,0.04
                        -fe_grid_long_ribs 3 -fe_grid_trans_ribs 3 -fe_interval 10 -fe_mass_scaling auto
                   REGEX "^\\[pack\\] stage 1: geogrid 1 at z = 0.04"
                   SUMMARY ${grid}/summary.json "pack_trims['0']['sheet'] == 0 and pack_trims['0']['removed'] == pack_trims['0']['above_cut'] > 0"
                           ${grid}/summary.json "pack_trims['0']['after'] == pack_trims['0']['before'] - pack_trims['0']['removed'] > 0"
                           ${grid}/summary.json "pack_trims['0']['later'] > 100 and pack_facet_contacts > 0"
                           ${grid}/summary.json "pack_trims['0']['later_lowest_centre'] > pack_trims['0']['cut'] - 0.0142"
                           ${grid}/summary.json "0.3 < porosity_interior < 0.45")

# The seam at a sheet: a 0.19 x 0.09 m box packed to 0.1 m with no sheet (the reference) and with
# one strip of the demo's SS-0 grid (6 x 4 ribs, pitches 37.0 and 29.0 mm, 1 mm clear of the x
# walls) at z = 0.06 m, placed by press (the default: laid 2 mean diameters = 20.4 mm higher, the
# particles above removed, pressed down to its level) and by cut. tools/porosity_profile.py
# compares the 10 mm of sand under the sheet's bottom face and over its top face with the
# reference's at the same heights (interior one largest diameter from the walls).
# Measured with -pack_seed 1, 2, 3 (each against its own reference; the tests run seed 1):
#   press: under +0.033 +0.039 +0.028, over +0.014 +0.013 +0.016
#   cut:   under +0.091 +0.084 +0.099, over +0.026 +0.009 +0.021
# so 0.05 passes press by at least 0.011 and fails cut by at least 0.034 (under the sheet);
# 0.02 is not met under a pressed sheet (nor by any placement tried). (The remaining
# excess under a pressed sheet is the ribs' own wall effect, now the same on both faces: the
# 1 mm slices through a rib are as loose under it as over it. The 10 mm slice that holds the
# sheet stays about 0.08 looser than the reference whatever the placement.)
# The runs take 35-90 s each at np 2 (pack_seam_press 73-156 s on a machine at load 6-10).
# Each run: a held sheet after the press (the deepest grain overlap into a rib below 1 % of its
# radius: measured 5e-4), the trim removing exactly the particles above the press's cut.
set(seam ${CMAKE_CURRENT_BINARY_DIR}/seam)
set(seam_box -dem_box 0,0.19,0,0.09,0,0.35 -pack_top_z 0.1 -pack_layer_thickness 0.05 ${fast})
set(seam_grid -fe_grid_layers 1 -fe_grid_top_z 0.06 -fe_grid_length 0.188 -fe_grid_width 0.09
              -fe_grid_center 0.095,0.045 -fe_grid_long_ribs 4 -fe_grid_trans_ribs 6 -fe_interval 10
              -fe_mass_scaling auto)
set(profile ${FEDEM_H5PY_PYTHON} ${CMAKE_SOURCE_DIR}/tools/porosity_profile.py)
fedem_add_cli_test(NAME pack_seam_reference NP 2 TIMEOUT 240
                   ARGS ${deck} -out_dir ${seam}/N0 ${seam_box} -fe_grid_layers 0
                   REGEX "^\\[pack\\] [0-9]+ particles, porosity")
fedem_add_cli_test(NAME pack_seam_press NP 2 TIMEOUT 240
                   ARGS ${deck} -out_dir ${seam}/press ${seam_box} ${seam_grid}
                   REGEX "^\\[pack\\] sheets placed by press; the deepest grain overlap into a rib is"
                   SUMMARY ${seam}/press/summary.json "pack_sheet_placement == 'press' and pack_rib_overlap < 0.01 and pack_facet_contacts > 0"
                           ${seam}/press/summary.json "pack_trims['0']['removed'] == pack_trims['0']['above_cut'] > 0 and abs(pack_trims['0']['cut'] - (0.06 + 0.0204 - 0.00065)) < 1e-9")
fedem_add_cli_test(NAME pack_seam_cut NP 2 TIMEOUT 240
                   ARGS ${deck} -out_dir ${seam}/cut ${seam_box} ${seam_grid} -pack_sheet_placement cut
                   REGEX "^\\[pack\\] sheets placed by cut"
                   SUMMARY ${seam}/cut/summary.json "pack_rib_overlap < 0.01 and pack_trims['0']['removed'] == pack_trims['0']['above_cut'] > 0 and abs(pack_trims['0']['cut'] - (0.06 - 0.00065)) < 1e-9")
set_tests_properties(pack_seam_reference PROPERTIES FIXTURES_SETUP pack_seam_N0)
set_tests_properties(pack_seam_press PROPERTIES FIXTURES_SETUP pack_seam_press_run)
set_tests_properties(pack_seam_cut PROPERTIES FIXTURES_SETUP pack_seam_cut_run)
add_test(NAME pack_seam_profile_press
         COMMAND ${profile} ${seam}/press/packing.h5 --against ${seam}/N0/packing.h5 --sheet-slabs 0.01 --max-diff 0.05)
set_tests_properties(pack_seam_profile_press PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED "pack_seam_N0;pack_seam_press_run")
# The same check fails on the cut's seam (the check can fail).
add_test(NAME pack_seam_profile_cut_fails
         COMMAND ${profile} ${seam}/cut/packing.h5 --against ${seam}/N0/packing.h5 --sheet-slabs 0.01 --max-diff 0.05)
set_tests_properties(pack_seam_profile_cut_fails PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED "pack_seam_N0;pack_seam_cut_run"
                     PASS_REGULAR_EXPRESSION "FAILED: beyond 0.05 of .*: sheet 0 under: \\+0\\.[0-9]+")

# Around a formation block (0.03 m thick, its cavity filled) and inside the two-part shear box
# (80 x 80 mm, halves 30 and 240 mm tall: the upper one above the clouds): no particle inside the
# bodies, every particle inside the container, a sensible porosity.
set(formation ${CMAKE_CURRENT_BINARY_DIR}/formation)
fedem_add_cli_test(NAME pack_formation NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${formation} -dem_box 0,0.08,0,0.08,0,0.3 -pack_top_z 0.08
                        -pack_layer_thickness 0.07 ${fast} -fe_formation -fe_formation_box 0,0.08,0,0.08,0,0.03
                        -fe_formation_cavity 0.03,0.05,0,0.08,0.01,0.03 -fe_formation_h 0.01
                        -dem_export_file ${formation}/particles.txt
                   REGEX "sample from z = 0.03 to 0.08 m"
                   SUMMARY ${formation}/summary.json "pack_base_z == 0.03 and 0.3 < porosity_interior < 0.45")
add_test(NAME pack_formation_outside_block
         COMMAND ${check_export} ${formation}/particles.txt --tolerance 0.05 --min-count 200
                 --outside 0,0.08,0,0.08,0,0.03 --inside 0,0.08,0,0.08,0.03,0.3)
set_tests_properties(pack_formation PROPERTIES FIXTURES_SETUP pack_formation_run)
set_tests_properties(pack_formation_outside_block PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED pack_formation_run)

set(shear ${CMAKE_CURRENT_BINARY_DIR}/shear_box)
fedem_add_cli_test(NAME pack_shear_box NP 2 TIMEOUT 180
                   ARGS ${deck} -out_dir ${shear} -dem_box 0,0.1,0,0.1,0,0.3 -pack_top_z 0.055
                        -pack_layer_thickness 0.07 ${fast} -pack_shear_box 0.08,0.08,0.03,0.24
                        -pack_cloud_fraction 0.3 -dem_export_file ${shear}/particles.txt
                   REGEX "^\\[pack\\] [0-9]+ particles, porosity"
                   SUMMARY ${shear}/summary.json "0.3 < porosity_interior < 0.45 and pack_particles > 200")
add_test(NAME pack_shear_box_inside
         COMMAND ${check_export} ${shear}/particles.txt --tolerance 0.05 --min-count 200
                 --inside 0.01,0.09,0.01,0.09,0,0.06)
# A cloud taller than the box's rim is a clear error (it threw grains out over the plates' edges).
add_test(NAME bad_input_pack_cloud_above_shear_box
         COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_error.sh
                 "^fedem: the cloud of layer 1 .* above the shear box's top 0.06 m: raise its upper height"
                 ${CMAKE_CURRENT_BINARY_DIR}/shear_box_low ${FEDEM_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:fedem>
                 ${deck} -out_dir ${CMAKE_CURRENT_BINARY_DIR}/shear_box_low -dem_box 0,0.1,0,0.1,0,0.3
                 -pack_top_z 0.055 -pack_layer_thickness 0.07 -pack_shear_box 0.08,0.08,0.03,0.03)
set_tests_properties(bad_input_pack_cloud_above_shear_box PROPERTIES TIMEOUT 30 PROCESSORS 2 ENVIRONMENT "${env}")
set_tests_properties(pack_shear_box PROPERTIES FIXTURES_SETUP pack_shear_run)
set_tests_properties(pack_shear_box_inside PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED pack_shear_run)

# The full-scale footing deck parses and sets up (the box, the sheets, the 18,000-particle first
# cloud), then stops at its first equilibrium check with the step cap of one step, naming the
# layer tolerance (0.1) that a layer under the next cloud settles to.
foreach(n 0 2)
  add_test(NAME pack_footing_deck_sets_up_N${n}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_error.sh
                   "^fedem: layer 1 \\(0-0.047[0-9]* m\\) did not settle in 1 steps .*tolerance 0.100000\\): raise -pack_max_steps or -pack_layer_tolerance$"
                   ${CMAKE_CURRENT_BINARY_DIR}/footing_N${n}
                   ${FEDEM_MPIEXEC} --oversubscribe -np 2 $<TARGET_FILE:fedem> ${CMAKE_SOURCE_DIR}/inputs/pack-footing.opts
                   -out_dir ${CMAKE_CURRENT_BINARY_DIR}/footing_N${n} -fe_grid_layers ${n}
                   -pack_file ${CMAKE_CURRENT_BINARY_DIR}/footing_N${n}/packing.h5 -checkpoint_minutes 0
                   -pack_max_steps 1 -pack_check_every 1
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pack_footing_deck_sets_up_N${n} PROPERTIES TIMEOUT 60 PROCESSORS 2 ENVIRONMENT "${env}")
endforeach()

# -dem_steps is read with the DEM options, but the packing's layers decide the run's length.
fedem_add_error_test(NAME pack_dem_steps NP 2
                     REGEX "^fedem: option -dem_steps does not apply to -study pack: each layer settles to -pack_tolerance \\(-pack_max_steps caps one settling\\)$"
                     ARGS ${CMAKE_SOURCE_DIR}/inputs/pack-demo.opts -dem_steps 100)
