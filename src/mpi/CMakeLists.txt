target_sources(fedem_mpi PRIVATE error.cpp reduce.cpp slab_decomposition.cpp neighbor_exchange.cpp phase_timer.cpp options.cpp option_table.cpp
                                all_to_all.cpp sort_owners.cpp sf_word_sum.cpp)
