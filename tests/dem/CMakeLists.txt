fedem_add_mpi_test(NAME dem_contact_law SOURCES test_contact_law.cpp NP 1 TIMEOUT 120)
fedem_add_mpi_test(NAME dem_mpi_invariants SOURCES test_mpi_invariants.cpp NP 1 2 3 TIMEOUT 180)
fedem_add_mpi_test(NAME dem_options SOURCES test_dem_options.cpp NP 1 TIMEOUT 30)
fedem_add_mpi_test(NAME dem_particle_io SOURCES test_particle_io.cpp NP 1 TIMEOUT 30)
