fedem_add_mpi_test(NAME dem_contact_law SOURCES test_contact_law.cpp NP 1 TIMEOUT 120)
fedem_add_mpi_test(NAME dem_mpi_invariants SOURCES test_mpi_invariants.cpp NP 1 2 3 TIMEOUT 180)
fedem_add_mpi_test(NAME dem_measure_kernels SOURCES test_measure_kernels.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME dem_love_weber SOURCES test_love_weber.cpp NP 1 3 TIMEOUT 60)
fedem_add_mpi_test(NAME dem_measure_rank_invariance SOURCES test_measure_rank_invariance.cpp NP 1 2 3 TIMEOUT 120)
target_compile_definitions(dem_measure_rank_invariance PRIVATE FEDEM_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
fedem_add_mpi_test(NAME dem_options SOURCES test_dem_options.cpp NP 1 TIMEOUT 30)
fedem_add_mpi_test(NAME dem_particle_io SOURCES test_particle_io.cpp NP 1 TIMEOUT 30)
# Rigid bodies: face geometry, body materials as given, prescribed motion, the footing's servo on a
# settled bed (bitwise against a serial run at np 2), particles added and removed.
fedem_add_mpi_test(NAME dem_bodies SOURCES test_bodies.cpp NP 1 2 TIMEOUT 240)
target_compile_definitions(dem_bodies PRIVATE FEDEM_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
# The packing's clouds: no overlap, the truncated-normal sizes, the same cloud on every rank.
fedem_add_mpi_test(NAME dem_particle_cloud SOURCES test_particle_cloud.cpp NP 1 2 3 TIMEOUT 60)
