# idl: dpw.idl compiled to C types by CycloneDDS' idlc, and the protocol beside it
# (topic names, per-topic QoS, participant set-up, RAII handles).
# The configuration strings (dds_config.h): no DDS header, for the commands and runners.
add_library(dpw_dds_config STATIC dds_config.cc)
target_include_directories(dpw_dds_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_dds_config PUBLIC dpw_common)

add_library(dpw_idl STATIC protocol.cc)
idlc_generate(TARGET dpw_idl_gen FILES ${CMAKE_CURRENT_SOURCE_DIR}/dpw.idl)
# The generated dpw.c is compiled into dpw_idl alone (PRIVATE); users include
# "idl/dpw.h" from the build tree.
target_include_directories(dpw_idl PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/..)
target_link_libraries(dpw_idl PRIVATE dpw_idl_gen PUBLIC dpw_dds_config dpw_common CycloneDDS::ddsc)
