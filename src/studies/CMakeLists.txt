# The studies (-study NAME), their shared building blocks (common/) and the front door.
target_sources(fedem_studies PRIVATE front_door.cpp registry.cpp dem_study.cpp tension_study.cpp heap_study.cpp pack_study.cpp
                                footing/footing_study.cpp footing/footing_options.cpp footing/footing_stage.cpp
                                footing/footing_packing.cpp footing/footing_resume.cpp footing/footing_profiles.cpp
                                footing/footing_curves.cpp footing/footing_checkpoint.cpp footing/footing_summary.cpp
                                footing/footing_k0.cpp footing/footing_bracket.cpp footing/footing_tail.cpp
                                shear/shear_study.cpp shear/shear_options.cpp shear/shear_rows.cpp)
target_sources(fedem_studies PRIVATE common/fe_bodies.cpp common/packing.cpp common/pack_options.cpp
                                common/pack_file.cpp)
