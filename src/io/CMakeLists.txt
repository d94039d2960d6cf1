target_sources(libfedem PRIVATE json.cpp hdf5_file.cpp)
