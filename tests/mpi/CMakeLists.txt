# src/mpi's building blocks, at one rank and split over three.
fedem_add_mpi_test(NAME mpi_exact_sum SOURCES test_exact_sum.cpp NP 1 3 TIMEOUT 60)
fedem_add_mpi_test(NAME mpi_fixed_point_sum SOURCES test_fixed_point_sum.cpp NP 1 3 TIMEOUT 30)
fedem_add_mpi_test(NAME mpi_options SOURCES test_options.cpp NP 1 2 TIMEOUT 30)
# The MPI test main itself: an ASSERT on one rank before a barrier ends the job (not a hang).
add_executable(mpi_failure_on_one_rank test_failure_on_one_rank.cpp)
target_link_libraries(mpi_failure_on_one_rank PRIVATE fedem_gtest_main)
add_test(NAME mpi_gtest_main_failure_on_one_rank
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_abort.sh 20 ${FEDEM_MPIEXEC} 2 $<TARGET_FILE:mpi_failure_on_one_rank>)
set_tests_properties(mpi_gtest_main_failure_on_one_rank PROPERTIES TIMEOUT 30 PROCESSORS 2
                     ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
