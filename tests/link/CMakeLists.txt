workcell_test(link_tests SOURCES wire_test.cpp sequence_test.cpp udp_test.cpp corpus_test.cpp
  DEPENDS workcell_link)
