target_sources(libfedem PRIVATE app.cpp dem_study.cpp geogrid_tension_study.cpp progress.cpp summary.cpp heap_study.cpp
                                coupled_checkpoint.cpp)
target_sources(libfedem PRIVATE checkpointing.cpp checkpoint_options.cpp stop_signal.cpp dem_checkpoint.cpp
                                measurements.cpp)
target_sources(libfedem PRIVATE study_run.cpp equilibrium.cpp fe_bodies.cpp packing.cpp pack_file.cpp
                                pack_study.cpp footing_study.cpp fixed_steps.cpp
                                shear_study.cpp)
