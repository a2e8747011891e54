# The reduced model. Its core, pinblast_reduced, depends on the standard library only: a plant
# embeds it alone (predictor.hpp is its one API header).
# Position-independent, so a plant can link it into its own shared library (and the C ABI's).
add_library(pinblast_reduced predictor.cpp calibration.cpp)
target_include_directories(pinblast_reduced PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pinblast>)
set_target_properties(pinblast_reduced PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The version, one place: project(VERSION ...) (reduced/version.hpp).
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/reduced/version.hpp @ONLY)

# Fitting its coefficients to full runs (NLopt), and a scene as its inputs.
add_library(pinblast_reduced_fit fit.cpp from_scene.cpp)
target_include_directories(pinblast_reduced_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_reduced_fit PUBLIC pinblast_reduced PRIVATE NLopt::nlopt Eigen3::Eigen)
