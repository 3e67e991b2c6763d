# idl: dpw.idl compiled to C types by CycloneDDS' idlc, and the protocol beside it
# (topic names, per-topic QoS, participant set-up, RAII handles).
add_library(dpw_idl STATIC protocol.cc)
idlc_generate(TARGET dpw_idl_gen FILES ${CMAKE_CURRENT_SOURCE_DIR}/dpw.idl)
target_include_directories(dpw_idl PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/..)
target_link_libraries(dpw_idl PUBLIC dpw_idl_gen dpw_common CycloneDDS::ddsc)
