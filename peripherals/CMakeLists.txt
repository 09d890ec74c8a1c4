# vepro_peripherals: the MMU, TMU, DCU and PLC of Fig. 5-4, usable and testable without the VM.
add_library(vepro_peripherals
  curve.cpp
  dcu.cpp
  fault.cpp
  feed.cpp
  mmu.cpp
  plc.cpp
  setpoint_io.cpp
  tmu.cpp
)
target_include_directories(vepro_peripherals PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vepro_peripherals PUBLIC Threads::Threads vepro_dy10)  # feed.h includes dy10/stream.h
