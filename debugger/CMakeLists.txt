# vepro_debugger: the step-through debugger over the VM (sessions, commands, views, traces) and its line editor.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
add_library(vepro_debugger stepper.cpp checkpoints.cpp symbols.cpp expression.cpp tracer.cpp session.cpp control.cpp views.cpp
            commands.cpp commands_state.cpp commands_control.cpp line_reader.cpp)
target_include_directories(vepro_debugger PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vepro_debugger PUBLIC vepro_vm nlohmann_json::nlohmann_json PRIVATE PkgConfig::LIBEDIT)
# GCC 12's -Wrestrict false positive inside libstdc++'s operator+ on `"text" + std::string` (GCC bug 105329, as in
# assembler/CMakeLists.txt): tracer.cpp and views.cpp build messages that way.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(vepro_debugger PRIVATE -Wno-restrict)
endif()
add_subdirectory(dap)
