# tests of idl/ (the protocol's configs; DDS on loopback only)
dpw_test(protocol_test protocol_test.cc LIBS dpw_idl)
