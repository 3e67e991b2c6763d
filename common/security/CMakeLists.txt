# security: DDS Security material (CA, identities, signed governance and permissions)
# made with OpenSSL's libcrypto; files and text only, nothing DDS-typed.
add_library(dpw_security bundle.cc ephemeral.cc pki.cc policy.cc)
target_include_directories(dpw_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_security PUBLIC dpw_common OpenSSL::Crypto)
