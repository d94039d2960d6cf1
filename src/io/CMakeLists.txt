target_sources(libfedem PRIVATE json.cpp hdf5_file.cpp snapshot_series.cpp)
target_sources(libfedem PRIVATE checkpoint.cpp)
