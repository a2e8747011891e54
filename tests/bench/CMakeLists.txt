# Benchmarks are programs, not tests: run them by hand (README, Speed).
find_package(benchmark REQUIRED)
foreach(name bench_gas bench_continuum bench_collisions)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pinblast_sim benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
# Setpoint publish-to-valve latency over loopback, against a second process (tests/dds_peer).
add_executable(bench_dds_latency bench_dds_latency.cpp)
target_link_libraries(bench_dds_latency PRIVATE pinblast_dds benchmark::benchmark)
target_include_directories(bench_dds_latency PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_dds_latency PRIVATE PINBLAST_DDS_PEER="$<TARGET_FILE:dds_peer>")
add_dependencies(bench_dds_latency dds_peer)
