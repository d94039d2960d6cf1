# Coupling tests (issue 4), serial groundwork: facets, particle-facet contact, Eq. 12 transfer.
fedem_add_mpi_test(NAME coupling_plate SOURCES test_plate_contact.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME coupling_rib SOURCES test_rib_contact.cpp NP 1 TIMEOUT 60)
