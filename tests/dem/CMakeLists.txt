fedem_add_mpi_test(NAME dem_contact_law SOURCES test_contact_law.cpp NP 1 TIMEOUT 120)
