# The strip footing study (-study footing) on a tiny fixture (fixture.opts: about 800
# particles, one geogrid sheet, a 40 mm footing; a few increments to failure):
#   footing_fixture_pack              the packing (-study pack), made once for the other tests
#   footing_curve_np1, _np2           the loading; every recorded increment met the tolerances of
#                                     the command line and the schedule (check_curve.py); np 2
#                                     also writes the checkpoints the resume tests use
#   footing_check_rejects_*           the check fails on the same rows with a tolerance they do
#                                     not meet (the check can fail)
#   footing_step_cap_stops_loading    an increment that cannot settle within -footing_max_steps
#                                     is the failure stop: recorded as not held, the run ends
#   footing_pressure_at_s_over_B      summary.json's pressure at s/B = 0.02 ... 0.15 against a hand
#                                     interpolation of the np 1 curve and tools/footing_compare.py
#   footing_hold_rejects_creep        a check that passed, the next not: the increment not held there
#   footing_bracket_resolved          the np 1 run's failure bracketed to -footing_resolution by going
#                                     back to the held state and halving the failed increment
#   footing_curve_increment_10,       the same fixture in 10 kPa increments: a bracket that agrees
#   footing_bracket_increment_size    with the 20 kPa run's (the failure rule is per kPa)
#   footing_curve_rank_invariance     np 1 and np 2: the same curve to the last digit
#   footing_resume_np1, _np2          the np 2 run resumed from its checkpoints at np 1 and 2: the
#                                     same curve; also from one rewritten without the curve's step
#                                     column (an earlier fedem's)
#   footing_curve_window_np2,         with the averaged FE residual (-fe_residual_window), and
#   footing_resume_window_np1         resumed at np 1 from its checkpoints: the same curve
#   footing_plot                      tools/plot_footing.py writes its PNG files; its field reading
#                                     gives the sheet's recorded largest displacement
#   footing_mechanism                 tools/footing_mechanism.py: in every increment the grains
#                                     under the footing's base moved down with it
#   footing_tail_np1                  the settlement-controlled tail after the first failure: from the
#                                     held state to 0.15 B at the prescribed speed (check_tail.py);
#                                     the pressure at s/B read through it (check_pressure_at.py)
#   footing_tail_resume_np2           resumed at np 2 from a checkpoint inside the tail: the same rows
#   bad_input_footing_*               one-line errors, non-zero exit
set(ft_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
set(ft_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(ft_deck ${CMAKE_CURRENT_SOURCE_DIR}/fixture.opts)
set(ft_pack ${ft_work}/pack-N1.h5)
# The loading: increments of 20 kPa, halved (down to 10 kPa) after one other than the first that
# settled more than 0.8 mm; failure when an increment settles more than 5 times the initial
# tangent's settlement per kPa without equilibrium (the first two: 1.6 mm, 0.04 B), bracketed to
# 2.5 kPa (the defaults). The tolerances are
# loose (the FE residual of this sheet under a 40 mm footing settles near 0.15-0.2), but they are
# what the check holds the recorded rows to. The sheet's fields are named at the first increment
# (-footing_field_pressure 20 kPa), which the resumed runs must name too.
set(ft_footing ${ft_deck} -study footing -pack_file ${ft_work}/pack-N{N}.h5
    -footing_width 0.04 -footing_friction 1.0 -footing_u 0.025 -footing_h 0.025 -footing_seat_pressure 1e3
    -footing_increment 20e3 -footing_min_increment 10e3 -footing_refine_settlement 0.02
    -footing_failure_settlement 0.04 -footing_max_settlement 0.3 -footing_max_steps 25000
    -footing_tolerance 2e-2 -footing_fe_tolerance 0.2 -footing_rest_speed 1e-3 -footing_sheet_rest_speed 1e-3
    -footing_pressure_tolerance 0.02
    -footing_check_every 200 -footing_gain 0.5 -footing_max_speed 0.01 -footing_field_pressure 20e3)
set(ft_run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC})

function(ft_test name)
  cmake_parse_arguments(T "" "PROCESSORS;SETUP;TIMEOUT" "REQUIRES;COMMAND;ENV" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${T_COMMAND})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_PROCESSORS}
                       ENVIRONMENT "${ft_env};${T_ENV}")
  if(T_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
  if(T_REQUIRES)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${T_REQUIRES}")
  endif()
endfunction()

ft_test(footing_fixture_pack PROCESSORS 1 SETUP footing_pack ENV CHECK=0
        COMMAND ${ft_run} 1 ${ft_work}/pack ${FEDEM_H5PY_PYTHON} -- ${ft_deck} -study pack -fe_grid_top_z 0.05
                -fe_grid_spacing 0.025 -pack_file ${ft_pack})
ft_test(footing_curve_np1 PROCESSORS 1 SETUP footing_np1 REQUIRES footing_pack ENV "CHECK_ARGS=--stop=failure"
        COMMAND ${ft_run} 1 ${ft_work}/np1 ${FEDEM_H5PY_PYTHON} -- ${ft_footing})
# Checkpoints every 400 steps (kept): increments end on equilibrium checks, every 200 steps of
# theirs, so some end on a checkpoint step, whose checkpoint is written one step later.
ft_test(footing_curve_np2 PROCESSORS 2 SETUP footing_np2 REQUIRES footing_pack ENV "CHECK_ARGS=--stop=failure"
        COMMAND ${ft_run} 2 ${ft_work}/np2 ${FEDEM_H5PY_PYTHON} -- ${ft_footing} -checkpoint_every 400)

# summary.json's pressure_at_s_over_B_kPa against a hand interpolation of the np 1 run's curve and
# against tools/footing_compare.py on it.
add_test(NAME footing_pressure_at_s_over_B
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_pressure_at.py ${ft_work}/np1
                 ${CMAKE_SOURCE_DIR}/tools)
set_tests_properties(footing_pressure_at_s_over_B PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED footing_np1)

# The check of footing_curve_np2 can fail: the same rows against a tolerance they do not all meet.
foreach(c "fe_tolerance:0.15:held with the FE residual ratio"
          "rest_speed:5e-4:held with the footing at"
          "increment:25e3:the schedule's target is")
  string(REPLACE ":" ";" c "${c}")
  list(GET c 0 option)
  list(GET c 1 value)
  list(GET c 2 message)
  ft_test(footing_check_rejects_${option} PROCESSORS 1 REQUIRES footing_np2 TIMEOUT 30
          COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_curve.py ${ft_work}/np2
                  --set=-footing_${option}=${value} "--expect-failure=${message}")
endforeach()

# A step cap the first increment cannot settle within (the release needs about 4,400 steps, the
# first increment about 8,200): the failure stop, a row not held, bearing capacity 0.
# Without the bracket's bisection (-footing_resolution 0): a capped increment ends the loading.
ft_test(footing_step_cap_stops_loading PROCESSORS 2 REQUIRES footing_pack ENV "CHECK_ARGS=--min-held=0 --stop=cap"
        COMMAND ${ft_run} 2 ${ft_work}/step_cap ${FEDEM_H5PY_PYTHON} -- ${ft_footing} -footing_max_steps 6000
                -footing_resolution 0)

# The bearing capacity bracketed: the np 1 run fails, goes back to the held state and halves the
# failed increment until the bracket [held, failed] is 2.5 kPa wide (-footing_resolution). The
# failure rule does not depend on the increment's size: the same fixture loaded in 10 kPa
# increments (footing_curve_increment_10) closes a bracket that agrees with the 20 kPa run's.
ft_test(footing_curve_increment_10 PROCESSORS 1 SETUP footing_inc10 REQUIRES footing_pack
        ENV "CHECK_ARGS=--stop=failure"
        COMMAND ${ft_run} 1 ${ft_work}/inc10 ${FEDEM_H5PY_PYTHON} -- ${ft_footing} -footing_increment 10e3)
# Held only at rest (-footing_hold_checks 3): in the np 1 run a check passes and the next does not
# (the footing stalled for a window, then crept on), and the increment is not held there.
add_test(NAME footing_hold_rejects_creep COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_creep.py
                                                 ${ft_work}/np1)
set_tests_properties(footing_hold_rejects_creep PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED footing_np1)
add_test(NAME footing_bracket_resolved
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_bracket.py ${ft_work}/np1)
set_tests_properties(footing_bracket_resolved PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED footing_np1)
add_test(NAME footing_bracket_increment_size
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_bracket.py ${ft_work}/np1 ${ft_work}/inc10)
set_tests_properties(footing_bracket_increment_size PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED "footing_np1;footing_inc10")

ft_test(footing_curve_rank_invariance PROCESSORS 1 REQUIRES "footing_np1;footing_np2" TIMEOUT 30
        COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/same_curve.py ${ft_work}/np1 ${ft_work}/np2
                "np 1 against np 2")
# The four cases of resume.sh split between the two (each resumed run loads on to the end):
# across rank counts (np 2's checkpoints at np 1) the bisection's and the earlier fedem's curve,
# at np 2 the one inside an increment and the one at a stage's end.
set(ft_resume_cases_np1 "bisection old")
set(ft_resume_cases_np2 "mid boundary")
foreach(np 1 2)
  ft_test(footing_resume_np${np} PROCESSORS ${np} REQUIRES footing_np2 ENV "CASES=${ft_resume_cases_np${np}}"
          COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ft_work}/np2 ${np}
                  ${ft_work}/resume_np${np} ${FEDEM_H5PY_PYTHON} -- ${ft_footing})
endforeach()

# The averaged FE residual (-fe_residual_window, 100 FE steps): the run is checkpointed and
# resumed at np 1 from its checkpoints, which must hold the averages: the same curve. (In this
# fixture the sheet's residual is not a rattling floor: the footing still creeps when an increment
# is held, and the averaged ratio sits near 0.2 as the instantaneous one does.) Increments of
# 10 kPa: with 20 kPa the averaged run fails at the second, and the resume would check one row.
set(ft_window ${ft_footing} -fe_residual_window 100 -footing_increment 10e3)
ft_test(footing_curve_window_np2 PROCESSORS 2 SETUP footing_window REQUIRES footing_pack
        ENV "CHECK_ARGS=--stop=failure"
        COMMAND ${ft_run} 2 ${ft_work}/window ${FEDEM_H5PY_PYTHON} -- ${ft_window} -checkpoint_every 400)
# Resumed from the checkpoint inside an increment, whose averages are the point (CASES=mid).
ft_test(footing_resume_window_np1 PROCESSORS 1 REQUIRES footing_window ENV CASES=mid
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ft_work}/window 1
                ${ft_work}/resume_window ${FEDEM_H5PY_PYTHON} -- ${ft_window})

add_test(NAME footing_plot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_plot.sh ${FEDEM_H5PY_PYTHON}
                                   ${CMAKE_SOURCE_DIR}/tools ${ft_work}/plots ${ft_work}/np1 ${ft_work}/step_cap)
set_tests_properties(footing_plot PROPERTIES TIMEOUT 60
                     FIXTURES_REQUIRED "footing_np1")
add_test(NAME footing_mechanism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_mechanism.sh ${FEDEM_H5PY_PYTHON}
                                        ${CMAKE_SOURCE_DIR}/tools ${ft_work}/np1 ${ft_work}/mechanism)
set_tests_properties(footing_mechanism PROPERTIES TIMEOUT 60
                     FIXTURES_REQUIRED "footing_np1")

# The settlement-controlled tail: the first failure ends the load control (-footing_resolution 0,
# the loading's rows as footing_step_cap's without the cap), then the footing goes back to the
# state held and is pushed at 10 mm/s to 0.15 B (6 mm), a row every 200 steps (0.04 mm);
# checkpointed every 2000 steps, and resumed at np 2 from one inside the tail.
set(ft_tail ${ft_footing} -footing_resolution 0 -footing_tail_settlement 0.15 -footing_tail_speed 0.01
    -footing_tail_record_every 200)
ft_test(footing_tail_np1 PROCESSORS 1 SETUP footing_tail REQUIRES footing_pack ENV "CHECK_ARGS=--stop=cap"
        COMMAND ${ft_run} 1 ${ft_work}/tail ${FEDEM_H5PY_PYTHON} -- ${ft_tail} -checkpoint_every 2000)
add_test(NAME footing_tail_rows COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tail.py ${ft_work}/tail)
set_tests_properties(footing_tail_rows PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED footing_tail)
add_test(NAME footing_tail_pressure_at_s_over_B
         COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_pressure_at.py ${ft_work}/tail
                 ${CMAKE_SOURCE_DIR}/tools)
set_tests_properties(footing_tail_pressure_at_s_over_B PROPERTIES TIMEOUT 30 FIXTURES_REQUIRED footing_tail)
ft_test(footing_tail_resume_np2 PROCESSORS 2 REQUIRES footing_tail
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_tail.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC} ${ft_work}/tail 2
                ${ft_work}/tail_resume ${FEDEM_H5PY_PYTHON} -- ${ft_tail})
fedem_add_error_test(NAME footing_tail_speed NP 2 REGEX "^fedem: -footing_tail_speed must be in \\(0, -footing_max_speed."
                     ARGS ${ft_footing} -footing_tail_settlement 0.1 -footing_tail_speed 0.5)

# Bad footing input: one line, non-zero exit on every rank, nothing written
# (fedem_add_error_test, tests/CMakeLists.txt). A "]" in a REGEX is written "." (CMake's lists
# would take it for the end of a bracket).
fedem_add_error_test(NAME footing_wider_than_box NP 2
                     REGEX "^fedem: the footing \\(-footing_width, -footing_length, -footing_center_x\\) does not fit in the box \\(-dem_box\\)$"
                     ARGS ${ft_footing} -footing_width 0.25)
fedem_add_error_test(NAME footing_off_centre NP 1
                     REGEX "^fedem: the footing \\(-footing_width, -footing_length, -footing_center_x\\) does not fit in the box"
                     ARGS ${ft_footing} -footing_center_x 0.19)
fedem_add_error_test(NAME footing_negative_increment NP 2 REGEX "^fedem: -footing_increment must be > 0 \\(Pa\\); it is -5e3$"
                     ARGS ${ft_footing} -footing_increment -5e3)
fedem_add_error_test(NAME footing_min_increment_above_increment NP 1
                     REGEX "^fedem: -footing_min_increment must be in \\(0, -footing_increment.$"
                     ARGS ${ft_footing} -footing_min_increment 30e3)
fedem_add_error_test(NAME footing_pressure_tolerance NP 2 REGEX "^fedem: -footing_pressure_tolerance must be in \\(0, 1\\); it is 1.5$"
                     ARGS ${ft_footing} -footing_pressure_tolerance 1.5)
fedem_add_error_test(NAME footing_gain NP 1 REGEX "^fedem: -footing_gain must be in \\(0, 1.; it is 0$"
                     ARGS ${ft_footing} -footing_gain 0)
fedem_add_error_test(NAME footing_check_every NP 1 REGEX "^fedem: -footing_check_every must be >= 1; it is 0$"
                     ARGS ${ft_footing} -footing_check_every 0)
fedem_add_error_test(NAME footing_failure_rule NP 1
                     REGEX "^fedem: option -footing_failure_rule: 'speedy' is not one of secant, settlement$"
                     ARGS ${ft_footing} -footing_failure_rule speedy)
fedem_add_error_test(NAME footing_resolution NP 2 REGEX "^fedem: -footing_resolution must be >= 0 \\(Pa\\); it is -1$"
                     ARGS ${ft_footing} -footing_resolution -1)
fedem_add_error_test(NAME footing_failure_compliance NP 1 REGEX "^fedem: -footing_failure_compliance must be > 1; it is 0.5$"
                     ARGS ${ft_footing} -footing_failure_compliance 0.5)
fedem_add_error_test(NAME footing_hold_checks NP 2 REGEX "^fedem: -footing_hold_checks must be >= 1; it is 0$"
                     ARGS ${ft_footing} -footing_hold_checks 0)
fedem_add_error_test(NAME footing_misspelled NP 2 REGEX "unknown option -footing_incremnt 5e3 \\(did you mean -footing_increment\\?\\)"
                     ARGS ${ft_footing} -footing_incremnt 5e3)
# The footing study places the sheets by -footing_u/-footing_h: a different -fe_grid_top_z is refused.
fedem_add_error_test(NAME footing_grid_top_z_conflict NP 2
                     REGEX "^fedem: -fe_grid_top_z 0.040000 / -fe_grid_spacing .* the footing study places the sheets by -footing_u and -footing_h"
                     ARGS ${ft_footing} -fe_grid_top_z 0.04)
# The fixture's packing has one sheet; a run with none must not load it.
fedem_add_error_test(NAME footing_pack_file_other_sheets NP 2
                     REGEX "^fedem: packing file '.*pack-N1.h5' has 1 geogrid sheet\\(s\\) .* this run asks for 0 \\(-fe_grid_layers\\)"
                     ARGS ${ft_footing} -fe_grid_layers 0 -pack_file ${ft_pack})
# An equilibrium tolerance no state meets: the release stage cannot seat the footing within its
# step cap, and says which measure is out (every measure with its tolerance).
fedem_add_error_test(NAME footing_tolerance_unreachable NP 2
                     REGEX "^fedem: the footing could not be seated: release: no equilibrium within 2000 steps \\(unbalanced [0-9.e+-]+ \\(tol 1\\.0e-09\\), FE residual .*: raise -footing_max_steps or the tolerances$"
                     ARGS ${ft_footing} -footing_tolerance 1e-9 -footing_max_steps 2000)
# -dem_steps is read with the DEM options, but the footing's stages decide the run's length.
fedem_add_error_test(NAME footing_dem_steps NP 2
                     REGEX "^fedem: option -dem_steps does not apply to -study footing: the loading runs to failure, .*\\(-footing_max_steps caps one increment\\)$"
                     ARGS ${CMAKE_SOURCE_DIR}/inputs/footing-demo.opts -dem_steps 100)
foreach(t footing_pack_file_other_sheets footing_tolerance_unreachable)
  set_tests_properties(bad_input_${t} PROPERTIES FIXTURES_REQUIRED footing_pack TIMEOUT 120)
endforeach()

# The quick-start deck as shipped: it starts from its packing in inputs/data (the file's count of
# particles and sheets), releases the sheet, seats the footing and holds the first increment, and
# settles exactly as the README's demo runs did (their first rows of load_settlement.csv: 10 kPa
# at 0.589861 mm for N = 0, 0.760688 mm for N = 1; the run is deterministic at any rank count, so
# the tolerance is the 6 printed digits' rounding). Any change of rounding moves N = 1's: the
# condensed-stiffness evaluation of the sheet's bricks took it from 0.743676 (README, Sensitivity).
# N = 1's packing was remade with its sheet pressed into place (-pack_sheet_placement press, the
# default): 1.035174 mm, against 0.760688 mm from the cut packing shipped before. Holding a stage
# only after three checks in a row at rest (the mechanism's unbalanced-force ratio and the sheets'
# speed among them, the servo's pressure averaged over the window) ends the release and the first
# increment later: 0.586309 mm for N = 0 (0.589861 before), 1.038716 mm for N = 1 (1.035174).
set(demo_s0 0.586309)
set(demo_s1 1.038716)
foreach(n 0 1)
  set(demo_out ${CMAKE_CURRENT_BINARY_DIR}/work/demo_deck_N${n})
  fedem_add_cli_test(NAME footing_demo_deck_N${n} NP 2 TIMEOUT 300
                     ARGS inputs/footing-demo.opts -fe_grid_layers ${n} -out_dir ${demo_out} -footing_max_pressure 10e3 -footing_tail_settlement 0
                     SUMMARY ${demo_out}/summary.json
                     "bearing_capacity_kPa == 10 and geogrid_sheets == ${n} and abs(final_settlement_mm - ${demo_s${n}}) < 1e-6 and 0 < neighbor_rebuilds < 1000")
endforeach()
# The deck's paths are relative to its folder: the same run from another working directory finds
# the shipped packing (inputs/data) and gives the same settlement.
set(demo_out ${CMAKE_CURRENT_BINARY_DIR}/work/demo_deck_elsewhere)
fedem_add_cli_test(NAME footing_demo_deck_from_elsewhere NP 2 TIMEOUT 300 WORKDIR ${CMAKE_CURRENT_BINARY_DIR}
                   ARGS ${CMAKE_SOURCE_DIR}/inputs/footing-demo.opts -fe_grid_layers 0 -out_dir ${demo_out}
                        -footing_max_pressure 10e3 -footing_tail_settlement 0
                   REGEX "^\\[footing\\] packing .*/inputs/data/footing-demo-N0.h5: "
                   SUMMARY ${demo_out}/summary.json "bearing_capacity_kPa == 10 and abs(final_settlement_mm - ${demo_s0}) < 1e-6")
# A shipped input that is not there is an error, never a packing made on the quiet (-data_dir
# moves the deck's inputs to an empty folder).
fedem_add_error_test(NAME footing_missing_packing NP 2
                     REGEX "^fedem: packing file '.*/no_data/data/footing-demo-N1.h5' does not exist \\(-pack_file\\)"
                     ARGS ${CMAKE_SOURCE_DIR}/inputs/footing-demo.opts -data_dir ${CMAKE_CURRENT_BINARY_DIR}/no_data)

# tools/footing_compare.py: the pressure at fixed settlement ratios and the bearing capacity ratios
# against a hand interpolation of two synthetic curves (no fedem run).
# tools/footing_ensemble.py: its means, SDs, 95 % intervals and BCR verdicts on a synthetic ensemble.
add_test(NAME footing_ensemble_tool COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble.py)
set_tests_properties(footing_ensemble_tool PROPERTIES TIMEOUT 30)
add_test(NAME footing_compare_tool COMMAND ${FEDEM_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_compare.py)
set_tests_properties(footing_compare_tool PROPERTIES TIMEOUT 30)
