# The thesis listings run as shipped: the commands of examples/thesis/README.md's marked block, exactly as
# written, through the built `vepro` in a fresh directory (examples/ linked in), must succeed and print what
# the README says they print.
# Invoked as: cmake -DVEPRO=<vepro> -DSRC=<repo> -DOUT=<dir> -P thesis_readme.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(CREATE_LINK ${SRC}/examples ${OUT}/examples SYMBOLIC)
file(READ ${SRC}/examples/thesis/README.md readme)
string(FIND "${readme}" "<!-- tests/vm/thesis_readme.cmake runs exactly the commands of this block -->" marker)
if(marker EQUAL -1)
  message(FATAL_ERROR "examples/thesis/README.md lost the marked command block")
endif()
string(SUBSTRING "${readme}" ${marker} -1 rest)
string(REGEX MATCH "```sh\n([^`]*)```" block "${rest}")
set(commands "${CMAKE_MATCH_1}")
if(NOT commands MATCHES "vepro asm examples/thesis/table5-3.vasm")
  message(FATAL_ERROR "the README block does not assemble Table 5-3:\n${commands}")
endif()
file(WRITE ${OUT}/commands.sh "${commands}")
get_filename_component(bin ${VEPRO} DIRECTORY)
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PATH=${bin}:$ENV{PATH}" sh -e ${OUT}/commands.sh
                WORKING_DIRECTORY ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the README commands failed (exit ${rc}):\n${commands}\n${out}${err}")
endif()
if(NOT out STREQUAL "identical\n")
  message(FATAL_ERROR "the README commands printed '${out}', not 'identical'")
endif()
# The summaries the README quotes.
foreach(summary "vepro run: 166626 setpoints, instructions: k0=817,"
                "instructions: k0=377 k1=200 k2=180 k3=200 k4=140,"
                "instructions: k0=717 k1=400,"
                "vepro run: 801129 setpoints, instructions: k0=55,")
  string(FIND "${err}" "${summary}" at)
  string(FIND "${readme}" "${summary}" documented)
  if(at EQUAL -1 OR documented EQUAL -1)
    message(FATAL_ERROR "'${summary}' is not both printed and in the README:\n${err}")
  endif()
endforeach()
# The check of Table 5-3's stream the README quotes ("Not machine jobs"): exit 1, its first violation and count.
execute_process(COMMAND ${VEPRO} check table5-3.csv --stock-top 20 --clearance 2
                WORKING_DIRECTORY ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "first `(row [0-9]+: [^`]*)`" quoted "${readme}")
set(quoted "${CMAKE_MATCH_1}")
string(REGEX MATCH "violation: [^\n]*" first "${out}${err}")
string(FIND "${first}" "${quoted}" at)
if(NOT rc EQUAL 1 OR quoted STREQUAL "" OR NOT at EQUAL 11 OR NOT "${out}${err}" MATCHES "5083 violations")
  message(FATAL_ERROR "vepro check of table5-3.csv (exit ${rc}) is not what the README quotes ('${quoted}'):\n${out}${err}")
endif()
