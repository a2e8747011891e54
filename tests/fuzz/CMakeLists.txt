# The input loaders under fuzzing (docs/testing.md). The checks are one library: the libFuzzer
# targets (PINBLAST_FUZZ, a clang build of its own) and the replay of every committed regression
# input (every build, label unit) call the same code.
add_library(pinblast_fuzz_checks STATIC checks.cpp)
target_include_directories(pinblast_fuzz_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(pinblast_fuzz_checks PRIVATE PINBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pinblast_fuzz_checks PUBLIC pinblast_scene pinblast_calibration_file)

if(NOT PINBLAST_FUZZ)
  pinblast_test(test_fuzz_regressions unit test_fuzz_regressions.cpp)
  target_compile_definitions(test_fuzz_regressions PRIVATE
                             PINBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_fuzz_regressions PRIVATE pinblast_fuzz_checks)
  return()
endif()

# Seconds each target runs in the test command, and the longest one input may take (a hang).
set(PINBLAST_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
set(PINBLAST_FUZZ_TIMEOUT 5 CACHE STRING "Seconds one fuzzed input may take before it counts as a hang")

# pinblast_fuzz(NAME CHECK SEED_DIRS...): the libFuzzer program fuzz_NAME over checks.hpp's CHECK,
# its seeds copied at build time from the source folders (their *.yaml, recursively), run for
# PINBLAST_FUZZ_SECONDS by the ctest test fuzz_NAME (label fuzz). New inputs it finds accumulate
# in the build's corpus/NAME; a crashing one is written to artifacts/ and fails the test.
function(pinblast_fuzz name check)
  set(target fuzz_${name})
  add_executable(${target} fuzz_main.cpp)
  target_compile_definitions(${target} PRIVATE PINBLAST_FUZZ_CHECK=${check})
  target_link_libraries(${target} PRIVATE pinblast_fuzz_checks)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  set(files)
  foreach(dir ${ARGN})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${dir}/*.yaml ${dir}/*.txt)
    list(APPEND files ${found})
  endforeach()
  add_custom_command(OUTPUT ${seeds}/.copied
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${seeds}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${seeds}
    COMMAND ${CMAKE_COMMAND} -E copy ${files} ${seeds}
    COMMAND ${CMAKE_COMMAND} -E touch ${seeds}/.copied
    DEPENDS ${files}
    COMMENT "Copying the seeds of ${target}")
  add_custom_target(${target}_seeds ALL DEPENDS ${seeds}/.copied)
  add_dependencies(${target} ${target}_seeds)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}/)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  # -rss_limit_mb: well above a real scene's parse; -max_len: the largest seed is about 2 kB.
  add_test(NAME ${target}
           COMMAND ${target} -max_total_time=${PINBLAST_FUZZ_SECONDS}
                   -timeout=${PINBLAST_FUZZ_TIMEOUT} -rss_limit_mb=2048 -max_len=8192
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/yaml.dict -print_final_stats=1
                   -artifact_prefix=${artifacts} ${corpus} ${seeds})
  # The fuzzer's own limits end it; ctest's is for a fuzzer that cannot stop.
  math(EXPR limit "${PINBLAST_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(${target} PROPERTIES LABELS fuzz TIMEOUT ${limit})
  # The committed regression inputs, once each, through the fuzzer build's sanitizers.
  add_test(NAME ${target}_regressions
           COMMAND ${target} -runs=0 ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/${name})
  set_tests_properties(${target}_regressions PROPERTIES LABELS fuzz)
endfunction()

pinblast_fuzz(scene scene_text ${PROJECT_SOURCE_DIR}/scenes)
pinblast_fuzz(set set_overrides ${CMAKE_CURRENT_SOURCE_DIR}/seeds/set)
pinblast_fuzz(calibration calibration_text ${PROJECT_SOURCE_DIR}/reduced/calibration)
