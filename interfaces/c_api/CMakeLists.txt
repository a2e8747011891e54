# The reduced predictor for C: libpinblast_predict, a shared library whose one header is
# pinblast_predict.h. It holds the model's core and the calibration loader, and links yaml-cpp
# privately (the loader's); nothing of C++ is in its interface.
add_library(pinblast_predict_c SHARED pinblast_predict.cpp)
add_library(pinblast::predict_c ALIAS pinblast_predict_c)
set_target_properties(pinblast_predict_c PROPERTIES
  OUTPUT_NAME pinblast_predict EXPORT_NAME predict_c
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(pinblast_predict_c PUBLIC
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pinblast_predict_c PRIVATE pinblast_calibration_file pinblast_reduced)

configure_file(pinblast_predict.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/pinblast_predict.pc @ONLY)
install(TARGETS pinblast_predict_c EXPORT pinblast_targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES pinblast_predict.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/pinblast_predict.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
