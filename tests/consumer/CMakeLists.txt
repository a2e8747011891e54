# A plant's own project against an installed pinblast: cmake -DCMAKE_PREFIX_PATH=PREFIX.
cmake_minimum_required(VERSION 3.25)
project(pinblast_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(pinblast 0.1 REQUIRED)
add_executable(predict predict.cpp)
target_link_libraries(predict PRIVATE pinblast::reduced)
