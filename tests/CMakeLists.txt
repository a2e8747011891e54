find_package(GTest REQUIRED)
include(GoogleTest)

# pinblast_test(NAME LABEL SOURCES...): one GoogleTest program, its tests registered with ctest
# under LABEL (unit, verification, regression, slow).
function(pinblast_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pinblast_sim pinblast_scene pinblast_output GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(verification)
if(PINBLAST_BENCHMARKS)
  add_subdirectory(bench)
endif()
