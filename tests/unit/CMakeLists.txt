# Every test_*.cpp here is one GoogleTest program labelled "unit".
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${tests})
  get_filename_component(name ${src} NAME_WE)
  pinblast_test(${name} unit ${src})
  target_compile_definitions(${name} PRIVATE
    PINBLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PINBLAST_CLI="$<TARGET_FILE:pinblast>")
  add_dependencies(${name} pinblast)
endforeach()
