# vepro_dap: the Debug Adapter Protocol server of `vepro dap` (framing, the request loop, the handlers) over a Session.
add_library(vepro_dap framing.cpp server.cpp adapter.cpp run.cpp variables.cpp)
target_link_libraries(vepro_dap PUBLIC vepro_debugger vepro_asm Threads::Threads)
