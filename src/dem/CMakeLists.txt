target_sources(fedem_dem PRIVATE material.cpp particle_store.cpp dem_system.cpp bodies.cpp neighbor_list.cpp migration.cpp
                                force_loop.cpp dem_measurements.cpp particle_io.cpp particle_cloud.cpp
                                dem_options.cpp particle_snapshot.cpp)
# Measurements (docs/model.md section 4).
target_sources(fedem_dem PRIVATE measured_contacts.cpp fabric.cpp box_stress.cpp box_porosity.cpp
                                particle_displacement.cpp contact_network.cpp)
