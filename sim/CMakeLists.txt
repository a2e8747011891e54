# The full solvers. Depends on Eigen and the standard library only (plus OpenMP for the cell loops).
add_library(pinblast_sim
  gas/large_particles.cpp
  gas/initial.cpp
  continuum/boundaries.cpp
  continuum/face_velocities.cpp
  continuum/final_stage.cpp
  continuum/heat_exchange.cpp
  continuum/initial_state.cpp
  continuum/lagrange_stage.cpp
  continuum/skeleton_stress.cpp
  continuum/sources.cpp
  continuum/time_step.cpp
  continuum/two_fluid.cpp
  continuum/velocity_stage.cpp
  particles/collisions.cpp
  particles/remap.cpp
  particles/packing.cpp
  particles/particle_model.cpp
  run.cpp
)
target_include_directories(pinblast_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pinblast>)
target_link_libraries(pinblast_sim PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
# The continuum solver's cell loops form both branches of a cell's choice and keep its own; with
# no floating-point traps assumed they run on vectors. Values are unchanged: each lane does the
# same IEEE operations (the flag only lets an operation run whose result is then discarded).
set(continuum_cell_loops
  continuum/face_velocities.cpp
  continuum/final_stage.cpp
  continuum/heat_exchange.cpp
  continuum/lagrange_stage.cpp
  continuum/skeleton_stress.cpp
  continuum/time_step.cpp
  continuum/two_fluid.cpp
  continuum/velocity_stage.cpp
)
set_source_files_properties(${continuum_cell_loops} PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
