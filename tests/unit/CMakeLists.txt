pinblast_tests(unit)
# The row loops' own test runs them on OpenMP threads.
target_link_libraries(test_row_shares PRIVATE OpenMP::OpenMP_CXX)
# The campaign tests read the database they check.
target_link_libraries(test_campaign PRIVATE pinblast_campaign SQLite::SQLite3)
if(PINBLAST_MPI)
  target_compile_definitions(test_campaign PRIVATE PINBLAST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The reduced model's tests use its core, its calibration files and the CLI.
target_link_libraries(test_reduced PRIVATE pinblast_reduced_io)
# The controller's tests: its core on the real calibration files.
target_link_libraries(test_controller PRIVATE pinblast_controller pinblast_reduced_io)
