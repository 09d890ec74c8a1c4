# vepro_object: the in-memory program image, the rule for its declarations, and the .vbin reader/writer.
add_library(vepro_object vbin.cpp config.cpp)
target_link_libraries(vepro_object PUBLIC vepro_isa)
# CRC-32 of the file trailer (and of the network frames, net/protocol.cpp) from zlib (Debian zlib1g-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(vepro_object PRIVATE ZLIB::ZLIB)
