# The hardware-in-the-loop tests: `pinblast hil` runs the controller and the valve simulator as two
# real processes over loopback DDS, each test in a partition of its own.
pinblast_tests(hil)
# The refusal test writes setpoints itself, over the DDS layer, with the pair's configuration.
target_link_libraries(test_hil PRIVATE pinblast_hil pinblast_dds)
