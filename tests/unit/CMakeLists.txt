pinblast_tests(unit)
# The row loops' own test runs them on OpenMP threads.
target_link_libraries(test_row_shares PRIVATE OpenMP::OpenMP_CXX)
# The campaign tests read the database they check.
target_link_libraries(test_campaign PRIVATE pinblast_campaign SQLite::SQLite3)
if(PINBLAST_MPI)
  target_compile_definitions(test_campaign PRIVATE PINBLAST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
# The reduced model's tests use its core, its calibration files and the CLI.
target_link_libraries(test_reduced PRIVATE pinblast_reduced_io SQLite::SQLite3)
# The DDS tests run over the real Cyclone DDS on loopback, with a second process (dds_peer).
target_link_libraries(test_dds PRIVATE pinblast_dds)
target_link_libraries(test_dds_allocation PRIVATE pinblast_dds)
target_compile_definitions(test_dds PRIVATE PINBLAST_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(test_dds dds_peer)
# The controller's tests: its core on the real calibration files.
target_link_libraries(test_controller PRIVATE pinblast_controller pinblast_reduced_io)
# The C ABI's tests: the shared library, against the C++ model and the calibration loader.
target_link_libraries(test_c_api PRIVATE pinblast_predict_c pinblast_reduced_io)
