# Debugger benchmark: backstep cost with and without checkpoints on a large job (the Rabbit pocket job).
add_executable(debugger_bench debugger_bench.cpp)
target_link_libraries(debugger_bench PRIVATE vepro_debugger)
