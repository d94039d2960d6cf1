target_sources(libfedem PRIVATE material.cpp particle_store.cpp dem_system.cpp particle_io.cpp
                                dem_options.cpp particle_snapshot.cpp)
