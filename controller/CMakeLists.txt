# The controller's core: objective, optimiser, estimator, envelope, loop. The reduced model and
# NLopt only: no YAML, DDS or I/O (those are the edge's, interfaces/).
add_library(pinblast_controller objective.cpp optimiser.cpp estimator.cpp envelope.cpp loop.cpp)
target_include_directories(pinblast_controller PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pinblast>)
target_link_libraries(pinblast_controller PUBLIC pinblast_reduced PRIVATE NLopt::nlopt)
