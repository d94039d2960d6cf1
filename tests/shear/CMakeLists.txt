# The direct-shear study (-study shear) through the real program: the demo deck
# (inputs/shear-demo.opts) on its shipped sample (5,603 grains of 2.5 mm in the 60 x 60 mm box),
# sheared 3 mm (past the peak at friction 0) at 40 mm/s, twice the deck's rate (the inertial number
# stays below 1e-3). Each run takes about 40,000 DE steps.
set(deck ${CMAKE_SOURCE_DIR}/inputs/shear-demo.opts)
set(env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(small -shear_max_displacement 3e-3 -shear_rate 0.04 -shear_record_every 250)

# At tan(phi_micro) = 0.68 and 50 kPa: the servo holds the platen within 1 % of the normal stress
# all through the shearing, the shear stress from the box halves and from the contacts across the
# shear plane agree within 2 % (their mean difference past the first tenth of the travel), the
# inertial number stays below 1e-3 and the largest angle reached lies in the range of dense sands.
fedem_add_cli_test(NAME shear_small_068 NP 2 TIMEOUT 300
                   ARGS ${deck} -out_dir ${work}/f068 ${small} -dem_friction 0.68
                   REGEX "^\\[shear\\] done: peak friction angle"
                   SUMMARY ${work}/f068/summary.json "servo_deviation_max <= 0.01"
                           ${work}/f068/summary.json "box_contact_shear_difference <= 0.02"
                           ${work}/f068/summary.json "inertial_number_max < 1e-3"
                           ${work}/f068/summary.json "25 <= peak_friction_angle_deg <= 55")

# Frictionless grains on the same sample: far weaker (a frictionless assembly keeps only the
# interlocking of its grains' shapes). Consolidated to an unbalanced-force ratio of 0.1 instead of
# the deck's 1e-2: frictionless grains creep on near 5e-2 (90,000 steps to reach it, two thirds of
# the run); at 0.1 the consolidation takes 32,500 steps and the peak is 10.45 deg (10.7 at 5e-2).
# Sheared 1.5 mm, not 3 (the 0.68 run's travel): past 0.5 mm the curve is nearly flat, its largest
# ratio to 1.5 mm 8.8 deg against 10.7 deg to 3 mm, still some 30 deg below the 0.68 sample's.
fedem_add_cli_test(NAME shear_small_frictionless NP 2 TIMEOUT 300
                   ARGS ${deck} -out_dir ${work}/f0 ${small} -dem_friction 0 -dem_rolling_beta 0 -shear_tolerance 0.1
                        -shear_max_displacement 1.5e-3
                   REGEX "^\\[shear\\] done: peak friction angle")
add_test(NAME shear_frictionless_weaker
         COMMAND ${FEDEM_H5PY_PYTHON} -c "import json,sys
a = json.load(open(sys.argv[1]))['results']; b = json.load(open(sys.argv[2]))['results']
print('peak angle: frictionless', a['peak_friction_angle_deg'], 'friction 0.68', b['peak_friction_angle_deg'])
sys.exit(0 if a['peak_friction_angle_deg'] < b['peak_friction_angle_deg'] - 10 else 1)"
                 ${work}/f0/summary.json ${work}/f068/summary.json)
# The shear band in the 0.68 run's last snapshot: displacement and rotation fields since the
# shearing began (the shear plane at 12 mm, a band of two mean diameters either side).
add_test(NAME shear_band_fields
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_band.py ${work}/f068 0.012 3e-3 5e-3)
set_tests_properties(shear_band_fields PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED shear_068)
# Its figure (tools/plot_shear.py --band): written from the snapshot's fields.
add_test(NAME shear_band_figure
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_SOURCE_DIR}/tools/plot_shear.py --band ${work}/f068 --out ${work}/band)
set_tests_properties(shear_band_figure PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED shear_068
                     PASS_REGULAR_EXPRESSION "wrote .*/band/shear_band.png")
set_tests_properties(shear_small_068 PROPERTIES FIXTURES_SETUP shear_068)
set_tests_properties(shear_small_frictionless PROPERTIES FIXTURES_SETUP shear_f0)
set_tests_properties(shear_frictionless_weaker PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED "shear_068;shear_f0")

# A run interrupted in the shearing and resumed from its checkpoint writes the uninterrupted run's
# shear.csv, byte for byte, at np 2 and resumed at np 1 (1.5 mm of travel, a checkpoint every
# 6,000 steps: the one resumed is about 10,000 steps before the end).
add_test(NAME shear_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${work}/resume 6000
                 -- ${deck} ${small} -shear_max_displacement 1.5e-3 -dem_friction 0.68)
set_tests_properties(shear_resume PROPERTIES TIMEOUT 400 PROCESSORS 2 ENVIRONMENT "${env}"
                     WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Bad input: a gap a grain could pass, a travel beyond half the box, a study without its box.
fedem_add_error_test(NAME shear_gap_too_wide NP 2 REGEX "-shear_gap 0.003.* lets grains through"
                     ARGS ${deck} -out_dir ${work}/bad ${small} -shear_gap 3e-3)
fedem_add_error_test(NAME shear_travel_too_long NP 2 REGEX "-shear_max_displacement 0.04.* half the box length"
                     ARGS ${deck} -out_dir ${work}/bad ${small} -shear_max_displacement 0.04)
fedem_add_error_test(NAME shear_no_box NP 2 REGEX "-study shear needs the box: -pack_shear_box"
                     ARGS ${deck} -out_dir ${work}/bad ${small} -pack_shear_box "")

# The sweep, plot and calibration tools' logic on synthetic runs (no fedem run): the Mohr-Coulomb
# fit recovers a known envelope, the bisection converges on a known phi(mu) within its budget, a
# target outside the bracket is refused.
add_test(NAME shear_tools COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_shear_tools.py)
set_tests_properties(shear_tools PROPERTIES TIMEOUT 60)

# A missing sample is an error, not a packing made on the quiet (-data_dir moves the deck's inputs
# to an empty folder); FE and interface options are refused (the study has no FE body).
fedem_add_error_test(NAME shear_missing_packing NP 2
                     REGEX "^fedem: packing file '.*/no_data/data/shear-demo.h5' does not exist \\(-pack_file\\)"
                     ARGS ${deck} -out_dir ${work}/bad -data_dir ${work}/no_data)
fedem_add_error_test(NAME shear_refuses_fe_options NP 2 REGEX "-fe_grid_layers.*does not apply to -study shear"
                     ARGS ${deck} -out_dir ${work}/bad -fe_grid_layers 1)
