cmake_minimum_required(VERSION 3.25)
project(pinblast VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -fno-math-errno: sqrt and friends inline and vectorise; no result changes (errno is never read).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno")

# The cell loops are written for the compiler's vectoriser; the host's own vector instructions
# (AVX2, AVX-512) make them about 1.5x faster than the x86-64 baseline (SSE2). OFF for a binary
# that must run on other machines (an embedded target, a cross build). -ffp-contract=off keeps
# a*b+c as two roundings, so both builds compute the same states bit for bit.
option(PINBLAST_NATIVE "Compile for the vector instructions of the build machine" ON)
option(PINBLAST_WERROR "Treat warnings as errors" OFF)
option(PINBLAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PINBLAST_BENCHMARKS "Build the Google Benchmark programs" ON)
# Two builds of a few test programs only (docs/testing.md), each in its own build folder with clang:
# the libFuzzer targets over the input loaders (tests/fuzz), and ThreadSanitizer over the tests
# that run threads (tests/tsan). Everything else is configured but left out of the build.
option(PINBLAST_FUZZ "Build the libFuzzer targets (clang; tests/fuzz)" OFF)
option(PINBLAST_TSAN "Build the thread tests with ThreadSanitizer (clang; tests/tsan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(PINBLAST_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native PINBLAST_HAS_MARCH_NATIVE)
  if(PINBLAST_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    # Eigen's own vector code is not needed (the cell loops are plain loops the compiler
    # vectorises), and its AVX-512 reductions trip GCC 12.2's false -Wmaybe-uninitialized in
    # avx512fintrin.h (GCC bug 105593, fixed in 12.3).
    add_compile_definitions(EIGEN_DONT_VECTORIZE)
  endif()
endif()
if(PINBLAST_WERROR)
  add_compile_options(-Werror)
endif()
if(PINBLAST_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex, std::function)
  # when the sanitizers instrument them.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PINBLAST_FUZZ OR PINBLAST_TSAN)
  if(PINBLAST_FUZZ AND PINBLAST_TSAN)
    message(FATAL_ERROR "PINBLAST_FUZZ and PINBLAST_TSAN are separate builds: give one")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PINBLAST_FUZZ and PINBLAST_TSAN need clang "
                        "(-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # Only the test programs of the build and what they link are built.
  set(PINBLAST_PART EXCLUDE_FROM_ALL)
  # The sanitizers' checks keep the `omp simd` loops from vectorising, which clang reports.
  add_compile_options(-Wno-pass-failed)
endif()
if(PINBLAST_FUZZ)
  # Coverage for the fuzzer's guidance in every library; the fuzzer's main only in its targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PINBLAST_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(SQLite3 REQUIRED)
find_package(NLopt REQUIRED)
# The plant's interfaces: Cyclone DDS's C API and its IDL compiler (idlc_generate).
find_package(CycloneDDS REQUIRED)
# Campaigns past one machine (mpirun -n N pinblast campaign ...): on when an MPI is found.
find_package(MPI COMPONENTS C)
option(PINBLAST_MPI "Share campaign runs among MPI ranks" ${MPI_C_FOUND})
if(PINBLAST_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "PINBLAST_MPI=ON but no MPI was found (install libopenmpi-dev)")
endif()

# Pipeline: scene -> sim (full solvers) -> reduced -> controller; interfaces is the edge
# (YAML, files, CLI, DDS) and may include the others, never the other way round.
add_subdirectory(sim ${PINBLAST_PART})
add_subdirectory(reduced ${PINBLAST_PART})
add_subdirectory(controller ${PINBLAST_PART})
add_subdirectory(interfaces ${PINBLAST_PART})
# cmake --install: the libraries, their headers, find_package(pinblast), the C ABI's pkg-config
# file, the pinblast command and the shipped calibrations (docs/embedding.md).
if(NOT PINBLAST_PART)
  include(cmake/install.cmake)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
