# tests/cross/headers_standalone.cmake — every public header compiles on its own for the target
# (cross.headers_standalone).
#
#   cmake -DCONFIG=<file> -P headers_standalone.cmake
#
# CONFIG sets NAME, CXX, FLAGS, INCLUDES and WORKDIR. The headers are globbed here, when the test runs, rather
# than at configure time, so a newly added header is covered without re-running CMake. Each gets a TU holding
# only its #include, written as a user would ("glint/..."), so a missing include shows up as an error.
cmake_minimum_required(VERSION 3.25)

include("${CONFIG}")

set(include_flags "")
foreach(dir IN LISTS INCLUDES)
  list(APPEND include_flags "-I${dir}")
endforeach()

file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
set(count 0)
set(failed "")
foreach(dir IN LISTS INCLUDES)
  file(GLOB_RECURSE headers RELATIVE "${dir}" "${dir}/glint/*.hpp" "${dir}/glint/*.h")
  list(SORT headers)
  foreach(header IN LISTS headers)
    string(MAKE_C_IDENTIFIER "${header}" stem)
    file(WRITE "${WORKDIR}/${stem}.cpp" "#include \"${header}\"\n")
    execute_process(COMMAND "${CXX}" ${FLAGS} ${include_flags} -c "${WORKDIR}/${stem}.cpp" -o "${WORKDIR}/${stem}.o"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
    math(EXPR count "${count} + 1")
    if(rc EQUAL 0)
      message("${NAME}: ok   ${header}")
    else()
      message("${NAME}: FAIL ${header}\n${out}")
      list(APPEND failed "${header}")
    endif()
  endforeach()
endforeach()

if(count EQUAL 0)
  message(FATAL_ERROR "${NAME}: no headers found under glint/ in ${INCLUDES}")  # never pass on nothing
endif()
if(failed)
  list(JOIN failed " " failed)
  message(FATAL_ERROR "${NAME}: headers that do not compile on their own: ${failed}")
endif()
list(JOIN FLAGS " " flag_text)
message("${NAME}: all ${count} headers compile on their own with ${flag_text}")
