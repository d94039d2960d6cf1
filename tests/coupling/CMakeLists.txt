# Coupling tests, serial groundwork: facets, particle-facet contact, Eq. 12 transfer.
fedem_add_mpi_test(NAME coupling_plate SOURCES test_plate_contact.cpp NP 1 TIMEOUT 60)
fedem_add_mpi_test(NAME coupling_rib SOURCES test_rib_contact.cpp NP 1 TIMEOUT 60)
# Energy balance of free particles against facets, no damping.
fedem_add_mpi_test(NAME coupling_energy SOURCES test_facet_energy.cpp NP 1 TIMEOUT 60)
# The -iface_ options, read by the coupling module: values, defaults, collective range errors.
fedem_add_mpi_test(NAME coupling_options SOURCES test_coupling_options.cpp NP 1 2 TIMEOUT 30)
# The coupled cycle across ranks: facet distribution, reduction into the FE owners, multiple time
# stepping, compared with a serial run of the same problem inside each test.
fedem_add_mpi_test(NAME coupling_parallel SOURCES test_coupled.cpp NP 1 2 3 TIMEOUT 120)

# The example deck, run to its end (60,000 DE steps: 17 s at np = 2 on a quiet host): the clamps
# carry the grains' weight plus the grid's own, and the facets the grains' (the walls are
# frictionless). The heap still rattles at the end, and what separates the reactions from the
# weights is the heap's and the grid's m a, of the size the unbalanced-force ratio measures: both
# ratios are asserted within twice that ratio, which must itself be below 1e-2 (measured: clamps
# / (grains + grid) = 0.99676, facets / grains = 0.99665, unbalanced force 5.06e-3).
set(heap_deck ${CMAKE_SOURCE_DIR}/inputs/heap-on-geogrid.opts)
set(heap_out ${CMAKE_CURRENT_BINARY_DIR}/heap_deck)
fedem_add_cli_test(NAME heap_deck_runs NP 2 TIMEOUT 400
                   ARGS ${heap_deck} -dem_output_every 20000 -out_dir ${heap_out}
                   REGEX "clamps carry [0-9.e+-]+ N; particles weigh 24.98[0-9]+ N"
                   SUMMARY ${heap_out}/summary.json "unbalanced_force_ratio < 1e-2"
                           ${heap_out}/summary.json "abs(clamp_reaction_over_weight - 1) < 2 * unbalanced_force_ratio"
                           ${heap_out}/summary.json "abs(interface_force_N / particle_weight_N - 1) < 2 * unbalanced_force_ratio")
