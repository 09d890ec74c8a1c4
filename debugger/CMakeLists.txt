# vepro_debugger: the step-through debugger over the VM (sessions, commands, views, traces) and its line editor.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
add_library(vepro_debugger stepper.cpp checkpoints.cpp symbols.cpp expression.cpp tracer.cpp session.cpp control.cpp views.cpp
            commands.cpp commands_state.cpp commands_control.cpp line_reader.cpp)
target_include_directories(vepro_debugger PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(vepro_debugger PUBLIC vepro_vm nlohmann_json::nlohmann_json PRIVATE PkgConfig::LIBEDIT)
add_subdirectory(dap)
