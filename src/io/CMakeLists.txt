target_sources(fedem_io PRIVATE json.cpp hdf5_file.cpp snapshot_series.cpp)
target_sources(fedem_io PRIVATE checkpoint.cpp)
