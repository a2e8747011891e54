pinblast_tests(unit)
