# The plant's DDS edge: the IDL compiled by idlc into C, and a thin C++ layer over Cyclone's C API.
# idlc's output is C and comes as an INTERFACE library that would compile it into every consumer:
# compile it once here instead.
idlc_generate(TARGET pinblast_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/pinblast.idl
              DEFAULT_EXTENSIBILITY final)
add_library(pinblast_dds_types STATIC)
target_link_libraries(pinblast_dds_types PRIVATE pinblast_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(pinblast_dds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The shipped loopback configuration is compiled in, so a binary needs neither the source tree nor
# the user's CYCLONEDDS_URI.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/loopback.xml PINBLAST_LOOPBACK_XML)
configure_file(loopback_xml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_xml.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS loopback.xml)

add_library(pinblast_dds dds.cpp topics.cpp config.cpp ${CMAKE_CURRENT_BINARY_DIR}/loopback_xml.cpp)
target_include_directories(pinblast_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pinblast_dds PUBLIC pinblast_dds_types CycloneDDS::ddsc)
