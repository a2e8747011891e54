# The edge: scene files, output files, the command line.
add_library(pinblast_scene scene/scene_yaml.cpp)
target_include_directories(pinblast_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_scene PUBLIC pinblast_sim PRIVATE yaml-cpp)

add_library(pinblast_output output/writers.cpp output/progress.cpp)
target_include_directories(pinblast_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_output PUBLIC pinblast_sim)

add_executable(pinblast cli/main.cpp)
target_link_libraries(pinblast PRIVATE pinblast_scene pinblast_output pinblast_sim)
