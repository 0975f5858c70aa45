# ctest format.clang_format: clang-format --dry-run --Werror over every C++
# source and header of the tree (CODE_STYLE.md; the version of Debian 12,
# clang-format 14, is the reference). Lists the files to reformat with
#   clang-format -i <file>
# Usage: cmake -DCLANG_FORMAT=<exe> -DSOURCE_DIR=<tree> -P format_check.cmake
set(_dirs app analysis bench core experiment fuzz player plots recordings stimuli study tests tools)
set(_files "")
foreach(_d IN LISTS _dirs)
  file(GLOB_RECURSE _found ${SOURCE_DIR}/${_d}/*.cpp ${SOURCE_DIR}/${_d}/*.h)
  list(APPEND _files ${_found})
endforeach()
list(FILTER _files EXCLUDE REGEX "/tests/fixtures/|/fuzz/corpus/")
list(LENGTH _files _count)
if(_count EQUAL 0)
  message(FATAL_ERROR "format check: no sources found under ${SOURCE_DIR}")
endif()
set(_bad "")
foreach(_f IN LISTS _files)
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${_f}
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    file(RELATIVE_PATH _rel ${SOURCE_DIR} ${_f})
    list(APPEND _bad ${_rel})
  endif()
endforeach()
if(_bad)
  list(LENGTH _bad _n)
  list(JOIN _bad "\n  " _list)
  message(FATAL_ERROR "${_n} of ${_count} files are not formatted as .clang-format says; run clang-format -i on:\n  ${_list}")
endif()
message(STATUS "${_count} files formatted as .clang-format says")
