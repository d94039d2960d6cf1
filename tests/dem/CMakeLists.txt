fedem_add_mpi_test(NAME dem_contact_law SOURCES test_contact_law.cpp NP 1 TIMEOUT 120)
fedem_add_mpi_test(NAME dem_mpi_invariants SOURCES test_mpi_invariants.cpp NP 1 2 3 TIMEOUT 180)
fedem_add_mpi_test(NAME dem_measure_kernels SOURCES test_measure_kernels.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME dem_love_weber SOURCES test_love_weber.cpp NP 1 3 TIMEOUT 60)
