pinblast_tests(regression)

# Rewrites tests/regression/answers/ from this build's results: after a change meant to alter them,
# and after a rename of a series scalar or a cell field. Review the diff before committing it.
add_custom_target(refresh-regression
  COMMAND ${CMAKE_COMMAND} -E env PINBLAST_REFRESH_ANSWERS=1 $<TARGET_FILE:test_shipped_scenes>
  DEPENDS test_shipped_scenes
  COMMENT "Rewriting tests/regression/answers from this build"
  VERBATIM)
