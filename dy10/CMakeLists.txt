# vepro_dy10: the ΔY10 codec, its streaming cursor, the variable-rate interpolator and the multi-axis container.
add_library(vepro_dy10 encode.cpp decode.cpp decode_reference.cpp decode_fast.cpp info.cpp stream.cpp container.cpp)
# Consumers write #include "dy10/dy10.h".
target_include_directories(vepro_dy10 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vepro_dy10 PRIVATE fmt::fmt)
