# Coupling tests (issue 4), serial groundwork: facets, particle-facet contact, Eq. 12 transfer.
fedem_add_mpi_test(NAME coupling_plate SOURCES test_plate_contact.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME coupling_rib SOURCES test_rib_contact.cpp NP 1 TIMEOUT 60)
# Energy balance of free particles against facets, no damping.
fedem_add_mpi_test(NAME coupling_energy SOURCES test_facet_energy.cpp NP 1 TIMEOUT 60)
# The -iface_ options, read by the coupling module: values, defaults, collective range errors.
fedem_add_mpi_test(NAME coupling_options SOURCES test_coupling_options.cpp NP 1 2 TIMEOUT 30)
# The coupled cycle across ranks: facet distribution, reduction into the FE owners, multiple time
# stepping, compared with a serial run of the same problem inside each test.
fedem_add_mpi_test(NAME coupling_parallel SOURCES test_coupled.cpp NP 1 2 3 TIMEOUT 120)

# The example deck runs (a short piece of it) and reports what its summary promises; its physics
# is asserted by coupling_parallel's heap test.
set(heap_deck ${CMAKE_SOURCE_DIR}/inputs/heap-on-geogrid.opts)
fedem_add_cli_test(NAME heap_deck_runs NP 2 TIMEOUT 60
                   ARGS ${heap_deck} -dem_steps 300 -dem_output_every 150 -out_dir ${CMAKE_CURRENT_BINARY_DIR}/heap_deck
                   PASS_REGEX "clamps carry [0-9.e+-]+ N; particles weigh 24.98[0-9]+ N")
