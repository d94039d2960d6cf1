# FE tests (issue 3), registered at the rank counts where they mean something.
fedem_add_mpi_test(NAME fe_element SOURCES test_hex8.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME fe_mesh SOURCES test_fe_mesh.cpp NP 1 2 3 TIMEOUT 60)
fedem_add_mpi_test(NAME fe_verification SOURCES test_verification.cpp NP 1 2 TIMEOUT 120)
fedem_add_mpi_test(NAME fe_solver SOURCES test_solver.cpp NP 1 2 3 TIMEOUT 120)
fedem_add_mpi_test(NAME fe_geogrid SOURCES test_geogrid.cpp NP 1 2 3 TIMEOUT 120)
