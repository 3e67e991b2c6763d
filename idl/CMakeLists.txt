# idl: dpw.idl compiled to C types by CycloneDDS' idlc; nothing else lives here.
add_library(dpw_idl STATIC)
idlc_generate(TARGET dpw_idl_gen FILES ${CMAKE_CURRENT_SOURCE_DIR}/dpw.idl)
target_link_libraries(dpw_idl PUBLIC dpw_idl_gen CycloneDDS::ddsc)
