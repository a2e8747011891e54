# The hardware-in-the-loop tests: `pinblast hil` runs the controller and the valve simulator as two
# real processes over loopback DDS, each test in a partition of its own. test_hil_security runs
# tools/make-dds-security.sh (bash, openssl) into each test's folder at test time.
pinblast_tests(hil)
# The refusal and security tests write setpoints themselves, over the DDS layer, with the pair's
# configuration.
foreach(t test_hil test_hil_security)
  target_link_libraries(${t} PRIVATE pinblast_hil pinblast_dds)
endforeach()
# The intruders are another process: tests/dds_peer command.
target_compile_definitions(test_hil_security PRIVATE PINBLAST_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(test_hil_security dds_peer)
