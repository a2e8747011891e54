# Benchmarks are programs, not tests: run them by hand (README, Speed).
find_package(benchmark REQUIRED)
add_executable(bench_gas bench_gas.cpp)
target_link_libraries(bench_gas PRIVATE pinblast_sim benchmark::benchmark)
