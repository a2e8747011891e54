pinblast_tests(regression)
target_link_libraries(test_shipped_calibrations PRIVATE pinblast_calibration_file)

# Rewrites tests/regression/answers/ from this build's results: after a change meant to alter them,
# and after a rename of a series scalar, a cell field or a prediction's quantity. Review the diff before committing it.
add_custom_target(refresh-regression
  COMMAND ${CMAKE_COMMAND} -E env PINBLAST_REFRESH_ANSWERS=1 $<TARGET_FILE:test_shipped_scenes>
  COMMAND ${CMAKE_COMMAND} -E env PINBLAST_REFRESH_ANSWERS=1
          $<TARGET_FILE:test_shipped_calibrations>
  DEPENDS test_shipped_scenes test_shipped_calibrations
  COMMENT "Rewriting tests/regression/answers from this build"
  VERBATIM)
