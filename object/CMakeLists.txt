# vepro_object: the in-memory program image and the .vbin reader/writer.
add_library(vepro_object vbin.cpp)
target_link_libraries(vepro_object PUBLIC vepro_isa)
