# Benchmarks are programs, not tests: run them by hand (README, Speed).
find_package(benchmark REQUIRED)
foreach(name bench_gas bench_continuum bench_collisions)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pinblast_sim benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
