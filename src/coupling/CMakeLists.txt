# Coupling of particles and finite elements (docs/model.md section 3): interface facets, particle-facet
# contact, force transfer to the FE nodes.
target_sources(fedem_coupling PRIVATE interface_facets.cpp facet_grid.cpp facet_contacts.cpp force_transfer.cpp
                                facet_exchange.cpp coupling.cpp coupling_options.cpp fe_supports.cpp)
