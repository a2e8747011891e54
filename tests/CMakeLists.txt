find_package(GTest REQUIRED)
include(GoogleTest)

# pinblast_test(NAME LABEL SOURCES...): one GoogleTest program, its tests registered with ctest
# under LABEL (unit, verification, regression, slow).
function(pinblast_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pinblast_sim pinblast_scene pinblast_output GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # Threads wait passively at barriers: ctest runs tests side by side, and spinning threads would
  # compete with the other tests for the cores.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                       DISCOVERY_TIMEOUT 60)
endfunction()

# pinblast_tests(LABEL): every test_*.cpp of the calling folder is one program labelled LABEL; the
# CLI tests find the real binary and the source tree through compile definitions.
function(pinblast_tests label)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    pinblast_test(${name} ${label} ${src})
    target_compile_definitions(${name} PRIVATE
      PINBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PINBLAST_CLI="$<TARGET_FILE:pinblast>")
    add_dependencies(${name} pinblast)
  endforeach()
endfunction()

# The two builds of a few programs only: the fuzz targets, the thread tests under ThreadSanitizer.
if(PINBLAST_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
if(PINBLAST_TSAN)
  add_subdirectory(tsan)
  return()
endif()

# A second process on the plant's DDS domain, for the DDS tests and the latency benchmark.
add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE pinblast_dds)

# A plant's view: install into a fresh prefix, build a C and a C++ program against it alone and
# compare their numbers with the installed pinblast predict's (about 10 s: slow). Not in the
# sanitizer build, whose installed libraries would need the sanitizers' runtime in the consumers.
if(NOT PINBLAST_SANITIZE)
  add_test(NAME consumer_programs_predict_as_pinblast_predict
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(consumer_programs_predict_as_pinblast_predict PROPERTIES LABELS slow)
endif()

add_subdirectory(unit)
add_subdirectory(verification)
add_subdirectory(regression)
add_subdirectory(slow)
add_subdirectory(hil)
add_subdirectory(fuzz)
if(PINBLAST_BENCHMARKS)
  add_subdirectory(bench)
endif()
