target_sources(fedem_fem PRIVATE exact_assembly.cpp hex8.cpp hex_mesh.cpp geogrid_mesh.cpp formation_mesh.cpp fe_mesh.cpp fe_model.cpp
                                fe_boundary.cpp fe_stiffness.cpp stable_step.cpp static_solve.cpp
                                dynamic_relaxation.cpp geogrid_tension.cpp fe_options.cpp fe_output.cpp)
