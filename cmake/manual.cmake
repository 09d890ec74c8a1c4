# Writes vepro.1, vepro.bash and _vepro into OUT_DIR by asking the built binary VEPRO (hidden --man, --completion).
# Usage: cmake -DVEPRO=... -DOUT_DIR=... -P manual.cmake
foreach(pair "--man;vepro.1" "--completion;bash;vepro.bash" "--completion;zsh;_vepro")
  list(POP_BACK pair file)
  execute_process(COMMAND ${VEPRO} ${pair} OUTPUT_FILE ${OUT_DIR}/${file} RESULT_VARIABLE failed)
  if(failed)
    file(REMOVE ${OUT_DIR}/${file})
    message(FATAL_ERROR "vepro ${pair} failed: ${failed}")
  endif()
endforeach()
