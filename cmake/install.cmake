# What a plant's software links, installed under CMAKE_INSTALL_PREFIX:
#   lib/                              libpinblast_reduced.a, libpinblast_controller.a, libpinblast_sim.a,
#                                     libpinblast_predict.so (the C ABI, interfaces/c_api/)
#   lib/pkgconfig/pinblast_predict.pc the C ABI for a plain cc
#   include/pinblast_predict.h        its header
#   include/pinblast/                 reduced/, controller/, sim/ headers, reduced/version.hpp
#   lib/cmake/pinblast/               find_package(pinblast): pinblast::reduced, ::controller, ::sim
#   bin/pinblast                      the command line
#   share/pinblast/calibration/       the shipped calibrations (pinblast predict's default)
include(CMakePackageConfigHelpers)

set(PINBLAST_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pinblast)

# The predictor core needs the standard library only; the controller adds NLopt, the solvers
# Eigen and OpenMP (static libraries: their private dependencies are the consumer's to link).
set_target_properties(pinblast_reduced PROPERTIES EXPORT_NAME reduced)
set_target_properties(pinblast_controller PROPERTIES EXPORT_NAME controller)
set_target_properties(pinblast_sim PROPERTIES EXPORT_NAME sim)
add_library(pinblast::reduced ALIAS pinblast_reduced)
add_library(pinblast::controller ALIAS pinblast_controller)
add_library(pinblast::sim ALIAS pinblast_sim)
install(TARGETS pinblast_reduced pinblast_controller pinblast_sim EXPORT pinblast_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(FILES reduced/predictor.hpp reduced/calibration.hpp
              ${PROJECT_BINARY_DIR}/generated/reduced/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pinblast/reduced)
install(DIRECTORY controller/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pinblast/controller
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY sim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pinblast/sim
        FILES_MATCHING PATTERN "*.hpp")

install(EXPORT pinblast_targets NAMESPACE pinblast:: DESTINATION ${PINBLAST_CMAKE_DIR})
configure_package_config_file(cmake/pinblastConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/pinblastConfig.cmake
                              INSTALL_DESTINATION ${PINBLAST_CMAKE_DIR})
# A calibration is read by the same major version only, so is the package.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/pinblastConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/pinblastConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/pinblastConfigVersion.cmake
        DESTINATION ${PINBLAST_CMAKE_DIR})

install(TARGETS pinblast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY reduced/calibration/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pinblast/calibration
        FILES_MATCHING PATTERN "*.yaml" PATTERN "campaigns" EXCLUDE)
