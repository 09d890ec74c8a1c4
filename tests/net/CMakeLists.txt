# Tests of vepro_net: frames and messages, the feed control, and the server on real loopback sockets.
add_executable(test_net protocol_test.cpp stream_test.cpp server_test.cpp)
target_link_libraries(test_net PRIVATE vepro_net GTest::gtest_main)
# The server tests use threads (server, runner, clients); TSan runs everything labelled `threads`.
gtest_discover_tests(test_net DISCOVERY_TIMEOUT 60 PROPERTIES LABELS threads TIMEOUT 120)
