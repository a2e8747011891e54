# The reduced model. Its core, pinblast_reduced, depends on the standard library only: a plant
# embeds it alone (predictor.hpp is its one API header).
add_library(pinblast_reduced predictor.cpp calibration.cpp)
target_include_directories(pinblast_reduced PUBLIC ${PROJECT_SOURCE_DIR})

# Fitting its coefficients to full runs (NLopt), and a scene as its inputs.
add_library(pinblast_reduced_fit fit.cpp from_scene.cpp)
target_include_directories(pinblast_reduced_fit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_reduced_fit PUBLIC pinblast_reduced PRIVATE NLopt::nlopt)
