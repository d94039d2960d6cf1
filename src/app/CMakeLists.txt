# The frame every study runs in: the run loop and its stages, checkpointing, signals, progress
# lines, measurements at stage ends, summary.json.
target_sources(fedem_app PRIVATE progress.cpp summary.cpp coupled_checkpoint.cpp)
target_sources(fedem_app PRIVATE checkpointing.cpp checkpoint_options.cpp stop_signal.cpp dem_checkpoint.cpp
                                measurements.cpp)
target_sources(fedem_app PRIVATE study_run.cpp study_frame.cpp equilibrium.cpp fixed_steps.cpp held_state.cpp)
