pinblast_tests(slow)
