target_sources(libfedem PRIVATE material.cpp particle_store.cpp dem_system.cpp neighbor_list.cpp migration.cpp
                                force_loop.cpp dem_measurements.cpp particle_io.cpp
                                dem_options.cpp particle_snapshot.cpp)
