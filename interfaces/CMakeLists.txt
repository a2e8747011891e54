# The edge: scene files, output files, the command line.
add_library(pinblast_scene scene/scene_yaml.cpp)
target_include_directories(pinblast_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_scene PUBLIC pinblast_sim PRIVATE yaml-cpp)

add_library(pinblast_output output/writers.cpp output/progress.cpp)
target_include_directories(pinblast_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_output PUBLIC pinblast_sim)

# Campaigns: designs expanded into runs, run as child processes, stored in SQLite.
# The code version stored with every campaign and run: the project version and, in a git checkout,
# the commit at configure time.
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE PINBLAST_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
set(PINBLAST_CODE_VERSION "${PROJECT_VERSION}")
if(PINBLAST_GIT_DESCRIBE)
  string(APPEND PINBLAST_CODE_VERSION "+${PINBLAST_GIT_DESCRIBE}")
endif()
add_library(pinblast_campaign campaign/design.cpp campaign/store.cpp campaign/runner.cpp
                              campaign/mpi.cpp campaign/command.cpp)
target_include_directories(pinblast_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(pinblast_campaign PRIVATE
                           PINBLAST_CODE_VERSION="${PINBLAST_CODE_VERSION}")
target_link_libraries(pinblast_campaign PUBLIC pinblast_scene PRIVATE SQLite::SQLite3 yaml-cpp)
if(PINBLAST_MPI)
  # The C API only: Open MPI's header would otherwise pull in its deprecated C++ bindings.
  target_compile_definitions(pinblast_campaign PRIVATE PINBLAST_HAS_MPI OMPI_SKIP_MPICXX
                                                       MPICH_SKIP_MPICXX)
  target_link_libraries(pinblast_campaign PRIVATE MPI::MPI_C)
endif()

# The default calibration: share/pinblast/calibration/ beside an installed pinblast (found from
# the executable's own location, so the install prefix may move), else the source tree's.
file(RELATIVE_PATH PINBLAST_CALIBRATION_FROM_BINDIR /${CMAKE_INSTALL_BINDIR}
     /${CMAKE_INSTALL_DATADIR}/pinblast/calibration)
# The reduced model's edge: campaign runs as its training set, calibration files, the commands.
# The calibration loader alone (position-independent: the C ABI's shared library holds it).
add_library(pinblast_calibration_file reduced/calibration_file.cpp)
target_include_directories(pinblast_calibration_file PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(pinblast_calibration_file PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pinblast_calibration_file PUBLIC pinblast_reduced PRIVATE yaml-cpp)
add_library(pinblast_reduced_io reduced/training_set.cpp reduced/commands.cpp)
target_include_directories(pinblast_reduced_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(pinblast_reduced_io PRIVATE
  PINBLAST_CODE_VERSION="${PINBLAST_CODE_VERSION}"
  PINBLAST_CALIBRATION_FROM_BINDIR="${PINBLAST_CALIBRATION_FROM_BINDIR}"
  PINBLAST_DEFAULT_CALIBRATION="${PROJECT_SOURCE_DIR}/reduced/calibration/continuum.yaml")
target_link_libraries(pinblast_reduced_io PUBLIC pinblast_calibration_file pinblast_reduced_fit pinblast_scene
                      PRIVATE pinblast_output SQLite::SQLite3 yaml-cpp)

# The plant's topics over DDS: IDL, QoS and the C++ layer over Cyclone's C API.
add_subdirectory(dds)

# Hardware in the loop: the controller and valve-simulator processes and the pair's runner.
add_library(pinblast_hil hil/config.cpp hil/common.cpp hil/control.cpp hil/valve_sim.cpp
                         hil/hil.cpp)
target_include_directories(pinblast_hil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_hil PUBLIC pinblast_controller pinblast_dds pinblast_reduced_io
                      pinblast_scene PRIVATE yaml-cpp)

add_executable(pinblast cli/main.cpp)
target_compile_definitions(pinblast PRIVATE PINBLAST_CODE_VERSION="${PINBLAST_CODE_VERSION}")
target_link_libraries(pinblast PRIVATE pinblast_campaign pinblast_reduced_io pinblast_scene pinblast_output
                                       pinblast_sim pinblast_hil)

# The predictor for C programs (pinblast_predict.h).
add_subdirectory(c_api)
