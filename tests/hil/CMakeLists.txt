# The hardware-in-the-loop tests: `pinblast hil` runs the controller and the valve simulator as two
# real processes over loopback DDS, each test in a partition of its own.
pinblast_tests(hil)
