# libfedem: every module below; each module lists its own sources.
add_library(libfedem STATIC)
set_target_properties(libfedem PROPERTIES OUTPUT_NAME fedem)
# The version, from project(): one definition for the help text, summary.json and checkpoints.
configure_file(fedem_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fedem_version.hpp @ONLY)
target_include_directories(libfedem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated
                                           ${METIS_INCLUDE_DIR})
target_link_libraries(libfedem PUBLIC PkgConfig::PETSC PkgConfig::HDF5MPI MPI::MPI_CXX
                      Eigen3::Eigen ${METIS_LIBRARY})

add_subdirectory(mpi)
add_subdirectory(io)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(app)
add_subdirectory(studies)

add_executable(fedem studies/main.cpp)
target_link_libraries(fedem PRIVATE libfedem)
# `fedem` with no arguments lists the decks of ./inputs, or else of the source tree's.
target_compile_definitions(fedem PRIVATE FEDEM_INPUTS_DIR="${PROJECT_SOURCE_DIR}/inputs")
install(TARGETS fedem RUNTIME DESTINATION bin)
