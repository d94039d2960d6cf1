# src/mpi's building blocks, at one rank and split over three.
fedem_add_mpi_test(NAME mpi_exact_sum SOURCES test_exact_sum.cpp NP 1 3 TIMEOUT 60)
fedem_add_mpi_test(NAME mpi_fixed_point_sum SOURCES test_fixed_point_sum.cpp NP 1 3 TIMEOUT 30)
fedem_add_mpi_test(NAME mpi_options SOURCES test_options.cpp NP 1 2 TIMEOUT 30)
