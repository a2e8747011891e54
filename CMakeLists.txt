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

option(PINBLAST_WERROR "Treat warnings as errors" OFF)
option(PINBLAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PINBLAST_BENCHMARKS "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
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

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Pipeline: scene -> sim (full solvers) -> reduced -> controller; interfaces is the edge
# (YAML, files, CLI, DDS) and may include the others, never the other way round.
add_subdirectory(sim)
add_subdirectory(interfaces)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
