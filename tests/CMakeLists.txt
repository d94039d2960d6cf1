# Test helpers.
#   fedem_add_mpi_test(NAME n SOURCES a.cpp ... NP 1 2 3 [TIMEOUT s])
# builds one GoogleTest binary linked to libfedem and registers it at every rank count (ranks
# beyond the 2 cores run oversubscribed; fine for correctness, meaningless for timing).
add_library(fedem_gtest_main STATIC mpi_gtest_main.cpp)
target_link_libraries(fedem_gtest_main PUBLIC libfedem GTest::gtest)

set(FEDEM_MPIEXEC ${MPIEXEC_EXECUTABLE})
function(fedem_add_mpi_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;NP" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE fedem_gtest_main)
  foreach(np ${T_NP})
    add_test(NAME ${T_NAME}_np${np}
             COMMAND ${FEDEM_MPIEXEC} --oversubscribe -np ${np} $<TARGET_FILE:${T_NAME}>)
    set_tests_properties(${T_NAME}_np${np} PROPERTIES TIMEOUT ${T_TIMEOUT} PROCESSORS ${np}
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endfunction()

#   fedem_add_cli_test(NAME n NP k ARGS ... [PASS_REGEX r] [FAIL_REGEX r] [WILL_FAIL] [TIMEOUT s])
# runs the real fedem program.
function(fedem_add_cli_test)
  cmake_parse_arguments(T "WILL_FAIL" "NAME;NP;TIMEOUT;PASS_REGEX" "ARGS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  add_test(NAME ${T_NAME} COMMAND ${FEDEM_MPIEXEC} --oversubscribe -np ${T_NP} $<TARGET_FILE:fedem> ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_NP}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  if(T_PASS_REGEX)
    set_tests_properties(${T_NAME} PROPERTIES PASS_REGULAR_EXPRESSION "${T_PASS_REGEX}")
  endif()
  if(T_WILL_FAIL)
    set_tests_properties(${T_NAME} PROPERTIES WILL_FAIL TRUE)
  endif()
endfunction()

add_subdirectory(dem)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()

add_test(NAME dem_bed_rank_invariance
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/rank_invariance.sh $<TARGET_FILE:fedem> ${FEDEM_MPIEXEC}
                 ${CMAKE_CURRENT_BINARY_DIR}/rank_invariance 1 2 3 --
                 -dem_particles_file ${CMAKE_CURRENT_SOURCE_DIR}/data/bed_4k.txt -dem_box 0,0.15,0,0.3,0,0.3
                 -dem_steps 2000 -dem_dt 2e-5 -dem_balance_every 2 -dem_balance_tol 1.0)
set_tests_properties(dem_bed_rank_invariance PROPERTIES TIMEOUT 120 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
