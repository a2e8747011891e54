# ThreadSanitizer over the tests that run threads (PINBLAST_TSAN, a clang build of its own;
# docs/testing.md): the solvers' row loops on two OpenMP threads, the row shares' own loop, the
# reduced model and the C ABI's predictor on several std::threads, and the DDS topics in one
# process (Cyclone's receive threads beside the test's). Only these tests are registered; each
# fails at its first report (tsan_options.cpp: halt_on_error=1).
#
# OpenMP is clang's libomp, whose barriers ThreadSanitizer cannot see by itself: the Archer tool
# (libarcher_static.a, shipped with libomp-14-dev), linked into each program, tells it of every
# barrier and task, so that the team's hand-overs are not reported as races.
string(REGEX MATCH "^[0-9]+" clang_major ${CMAKE_CXX_COMPILER_VERSION})
find_library(PINBLAST_ARCHER NAMES libarcher_static.a HINTS /usr/lib/llvm-${clang_major}/lib)
if(NOT PINBLAST_ARCHER)
  message(FATAL_ERROR "PINBLAST_TSAN needs libarcher_static.a (apt-get install libomp-${clang_major}-dev)")
endif()

# pinblast_tsan_test(NAME SOURCE FILTER): the program NAME of the test file SOURCE (from the other
# folders), its tests matching the GoogleTest FILTER registered with label tsan.
function(pinblast_tsan_test name source filter)
  add_executable(${name} ${source} tsan_options.cpp)
  target_link_libraries(${name} PRIVATE pinblast_sim pinblast_scene pinblast_output
                                        GTest::gtest_main ${PINBLAST_ARCHER} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PINBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             PINBLAST_CLI="$<TARGET_FILE:pinblast>")
  gtest_discover_tests(${name} TEST_FILTER ${filter} TEST_PREFIX tsan.
                       PROPERTIES LABELS tsan ENVIRONMENT OMP_WAIT_POLICY=PASSIVE
                       DISCOVERY_TIMEOUT 60)
endfunction()

set(t ${PROJECT_SOURCE_DIR}/tests)
pinblast_tsan_test(tsan_thread_independence ${t}/verification/test_thread_independence.cpp
                   "ThreadIndependence.*")
pinblast_tsan_test(tsan_row_shares ${t}/unit/test_row_shares.cpp "RowShares.row_loops_on_threads*"
                   OpenMP::OpenMP_CXX)
pinblast_tsan_test(tsan_reduced ${t}/unit/test_reduced.cpp
                   "Reduced.predictions_are_deterministic_and_thread_independent:ReducedFit.calibration_does_not_depend_on_the_threads"
                   pinblast_reduced_io)
pinblast_tsan_test(tsan_c_api ${t}/unit/test_c_api.cpp "CApi.one_predictor_shared_by_threads*"
                   pinblast_predict_c pinblast_reduced_io)
pinblast_tsan_test(tsan_dds ${t}/unit/test_dds.cpp "DdsTopics.*" pinblast_dds)
target_compile_definitions(tsan_dds PRIVATE PINBLAST_DDS_PEER="dds_peer is not built here: DdsProcesses do not run")

# The canary: a race on purpose must be reported, through Archer's view of an OpenMP row loop and
# through std::thread, with the options above.
add_executable(tsan_race_canary race_canary.cpp tsan_options.cpp)
target_link_libraries(tsan_race_canary PRIVATE pinblast_sim OpenMP::OpenMP_CXX ${PINBLAST_ARCHER})
target_include_directories(tsan_race_canary PRIVATE ${PROJECT_SOURCE_DIR})
foreach(kind rows threads)
  add_test(NAME tsan.race_on_purpose_in_${kind}_is_reported COMMAND tsan_race_canary ${kind})
  set_tests_properties(tsan.race_on_purpose_in_${kind}_is_reported PROPERTIES LABELS tsan
                       PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race")
endforeach()
