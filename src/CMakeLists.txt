# One static library per layer (docs/design.md, "Modules"), each linked only to the layers below
# it: mpi <- io <- dem, fem <- coupling <- app <- studies (dem and fem never see each other).
# A layer's include path holds only its own headers and those of the layers below it (each
# layer's directory is reached through a link in build/layers/<layer>/), so an upward #include
# does not compile and an upward call does not link. tools/check_layers.sh checks the same on the
# sources alone.
set(FEDEM_LAYER_ROOT ${CMAKE_CURRENT_BINARY_DIR}/layers)
# The version, from project(): one definition for the help text, summary.json and checkpoints.
configure_file(fedem_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fedem_version.hpp @ONLY)

#   fedem_layer(NAME name [BELOW layer...] [LIBS target...])
function(fedem_layer)
  cmake_parse_arguments(L "" "NAME" "BELOW;LIBS" ${ARGN})
  set(root ${FEDEM_LAYER_ROOT}/${L_NAME})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${L_NAME} ${root}/${L_NAME} SYMBOLIC)
  add_library(fedem_${L_NAME} STATIC)
  target_include_directories(fedem_${L_NAME} PUBLIC ${root})
  foreach(below ${L_BELOW})
    target_link_libraries(fedem_${L_NAME} PUBLIC fedem_${below})
  endforeach()
  target_link_libraries(fedem_${L_NAME} PUBLIC ${L_LIBS})
  add_subdirectory(${L_NAME})
endfunction()

fedem_layer(NAME mpi LIBS PkgConfig::PETSC MPI::MPI_CXX)
fedem_layer(NAME io BELOW mpi LIBS PkgConfig::HDF5MPI)
target_include_directories(fedem_io PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
fedem_layer(NAME dem BELOW io LIBS Eigen3::Eigen)
fedem_layer(NAME fem BELOW io LIBS Eigen3::Eigen ${METIS_LIBRARY})
target_include_directories(fedem_fem SYSTEM PUBLIC ${METIS_INCLUDE_DIR})
fedem_layer(NAME coupling BELOW dem fem)
fedem_layer(NAME app BELOW coupling)
fedem_layer(NAME studies BELOW app)

# Everything, for the tests.
add_library(libfedem INTERFACE)
target_link_libraries(libfedem INTERFACE fedem_studies)

add_executable(fedem studies/main.cpp)
target_link_libraries(fedem PRIVATE fedem_studies)
# `fedem` with no arguments lists the decks of ./inputs, or else of the source tree's.
target_compile_definitions(fedem PRIVATE FEDEM_INPUTS_DIR="${PROJECT_SOURCE_DIR}/inputs")
install(TARGETS fedem RUNTIME DESTINATION bin)
