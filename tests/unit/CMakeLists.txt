pinblast_tests(unit)
# The row loops' own test runs them on OpenMP threads.
target_link_libraries(test_row_shares PRIVATE OpenMP::OpenMP_CXX)
