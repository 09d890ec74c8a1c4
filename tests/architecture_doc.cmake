# Checks docs/design/architecture.md against the tree: every folder it names exists, every top-level source folder
# (one with a CMakeLists.txt) is in its folder table. Usage: cmake -DSRC=<source dir> -P architecture_doc.cmake
if(NOT SRC)
  message(FATAL_ERROR "architecture_doc.cmake: -DSRC=<source dir> is required")
endif()
set(page "${SRC}/docs/design/architecture.md")
file(READ "${page}" text)
set(problems "")

# Every backticked path with a folder part (`jobs/`, `export/viewer/`, `vm/kernel.cpp`) must exist.
string(REGEX MATCHALL "`[A-Za-z0-9_.-]+/[A-Za-z0-9_./-]*`" paths "${text}")
list(REMOVE_DUPLICATES paths)
foreach(quoted ${paths})
  string(REGEX REPLACE "^`(.*)`$" "\\1" path "${quoted}")
  string(REGEX REPLACE "/[^/]*$" "" folder "${path}")  # the folder part: jobs/pocket_plan.cpp -> jobs
  if(NOT IS_DIRECTORY "${SRC}/${folder}")
    string(APPEND problems "  ${page} names folder ${folder}/ (in `${path}`), which does not exist\n")
  elseif(NOT path MATCHES "/$" AND NOT EXISTS "${SRC}/${path}")
    string(APPEND problems "  ${page} names ${path}, which does not exist\n")
  endif()
endforeach()

# The folder table (between the folders markers) names every top-level folder CMake builds.
string(REGEX MATCH "<!-- folders[^>]*-->(.*)<!-- /folders -->" table "${text}")
if(NOT table)
  message(FATAL_ERROR "${page}: no folder table between <!-- folders --> and <!-- /folders -->")
endif()
set(table "${CMAKE_MATCH_1}")
file(GLOB children RELATIVE "${SRC}" "${SRC}/*")
foreach(child ${children})
  if(EXISTS "${SRC}/${child}/CMakeLists.txt" AND NOT table MATCHES "\\| `${child}/` \\|")
    string(APPEND problems "  top-level folder ${child}/ is built (it has a CMakeLists.txt) but not in ${page}'s folder table\n")
  endif()
endforeach()

if(problems)
  message(FATAL_ERROR "docs/design/architecture.md does not match the tree:\n${problems}")
endif()
list(LENGTH paths count)
message(STATUS "architecture.md: ${count} paths exist, every built folder is in the table")
