# libfedem: every module below; each module lists its own sources.
add_library(libfedem STATIC)
set_target_properties(libfedem PROPERTIES OUTPUT_NAME fedem)
target_include_directories(libfedem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${METIS_INCLUDE_DIR})
target_link_libraries(libfedem PUBLIC PkgConfig::PETSC PkgConfig::HDF5MPI MPI::MPI_CXX
                      Eigen3::Eigen ${METIS_LIBRARY})

add_subdirectory(mpi)
add_subdirectory(io)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(app)

add_executable(fedem app/main.cpp)
target_link_libraries(fedem PRIVATE libfedem)
install(TARGETS fedem RUNTIME DESTINATION bin)
