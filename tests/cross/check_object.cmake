# tests/cross/check_object.cmake — compile one TU for a Cortex-M and check what its object code needs.
#
#   cmake -DCONFIG=<file> -P check_object.cmake
#
# CONFIG is a file written by tests/cross/CMakeLists.txt that sets NAME (the ctest name, prefixed to every line),
# CXX, NM, SIZE, OBJDUMP and CXXFILT (these two may be empty), FLAGS and INCLUDES (lists), SOURCE, OBJECT and
# REQUIRED (the extern "C" functions the object must define).
#
# The object is never linked, so its undefined symbols are exactly what the code asks of the outside world. The
# rule is an allowlist: libgcc's integer helpers, plus the four block routines GCC itself emits for struct copies
# and zeroing (memcpy, memmove, memset, memcmp: GCC's manual requires every freestanding environment to provide
# them, and user code copying a returned Rgb or Vec3 needs them as much as the core). Those four are listed
# separately in the output. Anything else (floating point, allocation, exceptions, RTTI, any other libc
# function) fails, named, with its category.

cmake_minimum_required(VERSION 3.25)  # script mode: policies such as IN_LIST (CMP0057) need it

if(NOT CONFIG)
  message(FATAL_ERROR "usage: cmake -DCONFIG=<file> -P check_object.cmake")
endif()
include("${CONFIG}")

# Integer-only libgcc routines that a freestanding Cortex-M image may call: 64-bit multiply, shifts and compares,
# 32/64-bit division (and their divide-by-zero hooks), bit counting, Thumb-1 switch tables.
set(allowed_helpers
    __aeabi_lmul __aeabi_llsl __aeabi_llsr __aeabi_lasr __aeabi_lcmp __aeabi_ulcmp
    __aeabi_idiv __aeabi_uidiv __aeabi_idivmod __aeabi_uidivmod __aeabi_ldivmod __aeabi_uldivmod
    __aeabi_idiv0 __aeabi_ldiv0
    __muldi3 __ashldi3 __ashrdi3 __lshrdi3 __cmpdi2 __ucmpdi2 __negdi2
    __divsi3 __udivsi3 __modsi3 __umodsi3 __divdi3 __udivdi3 __moddi3 __umoddi3 __divmoddi4 __udivmoddi4
    __clzsi2 __clzdi2 __ctzsi2 __ctzdi2 __ffssi2 __ffsdi2 __popcountsi2 __popcountdi2 __paritysi2 __paritydi2
    __bswapsi2 __bswapdi2
    __gnu_thumb1_case_sqi __gnu_thumb1_case_uqi __gnu_thumb1_case_shi __gnu_thumb1_case_uhi
    __gnu_thumb1_case_si)

# GCC's freestanding contract (gcc.gnu.org/onlinedocs/gcc/Standards.html): emitted by the compiler, not called
# by glint; the boards provide them.
set(compiler_block_routines memcpy memmove memset memcmp)

# Why a symbol is not allowed; only for the message, since everything off the allowlist fails anyway.
function(classify sym out)
  if(sym MATCHES "^__aeabi_[fd]" OR sym MATCHES "^__aeabi_[a-z0-9]+2[fdh]$" OR sym MATCHES "^__.*(sf|df|tf|xf|hf)")
    set(kind "floating-point helper")
  elseif(sym MATCHES "^(malloc|free|calloc|realloc|aligned_alloc|posix_memalign|memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk)$"
         OR sym MATCHES "^_Z(nw|na|dl|da)")
    set(kind "allocation")
  elseif(sym MATCHES "^(__cxa_|__gxx_personality|_Unwind_|__aeabi_unwind|_ZTI|_ZTS|__dynamic_cast)"
         OR sym MATCHES "^_ZTV.*type_info")
    set(kind "exception/RTTI machinery")
  elseif(sym MATCHES "^(__aeabi_atexit|__dso_handle)$")
    set(kind "static destructor registration")
  elseif(sym MATCHES "^_Z")
    set(kind "C++ symbol with no definition in the core")
  elseif(sym MATCHES "^__aeabi_mem" OR sym MATCHES "^_?[A-Za-z][A-Za-z0-9_]*$" OR sym MATCHES "^__(assert_func|errno|stack_chk_)")
    set(kind "libc/libm function")  # memcpy, memset, strlen, printf, abort, sqrtf, _impure_ptr, ...
  else()
    set(kind "not an allowlisted integer helper")
  endif()
  set(${out} "${kind}" PARENT_SCOPE)
endfunction()

# Where each rejected symbol is used: -ffunction-sections gives every function its own .text.<name> section, so
# the relocation records name the functions that call it.
function(report_callers sym)
  execute_process(COMMAND "${OBJDUMP}" -r "${OBJECT}" OUTPUT_VARIABLE relocs)
  string(REGEX MATCHALL "RELOCATION RECORDS FOR \\[[^]\n]*\\]|\n[0-9a-fA-F]+ +R_[A-Z0-9_]+ +[^\n]+" items "${relocs}")
  set(section "")
  set(callers "")
  foreach(item IN LISTS items)
    if(item MATCHES "^RELOCATION RECORDS FOR \\[(.*)\\]$")
      set(section "${CMAKE_MATCH_1}")
    elseif(item MATCHES " ${sym}([+-]0x[0-9a-fA-F]+)?$" AND NOT section IN_LIST callers)
      list(APPEND callers "${section}")
    endif()
  endforeach()
  foreach(section IN LISTS callers)
    string(REGEX REPLACE "^\\.(text|rodata|data)\\." "" fn "${section}")
    if(CXXFILT AND fn MATCHES "^_Z")
      execute_process(COMMAND "${CXXFILT}" "${fn}" OUTPUT_VARIABLE fn OUTPUT_STRIP_TRAILING_WHITESPACE)
    endif()
    message("${NAME}:       ${sym} used in ${fn}")
  endforeach()
endfunction()

# --- compile -------------------------------------------------------------------------------------------------
set(include_flags "")
foreach(dir IN LISTS INCLUDES)
  list(APPEND include_flags "-I${dir}")
endforeach()
file(REMOVE "${OBJECT}")  # never judge a stale object
if(DEFINED ENV{GLINT_REPORT_DIR})
  file(REMOVE "$ENV{GLINT_REPORT_DIR}/cross.${NAME}.txt")
endif()
set(cmd "${CXX}" ${FLAGS} ${include_flags} -c "${SOURCE}" -o "${OBJECT}")
list(JOIN cmd " " cmd_text)
message("${NAME}: ${cmd_text}")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message("${out}")
  message(FATAL_ERROR "${NAME}: ${SOURCE} does not compile with these flags (see the diagnostics above)")
endif()

# --- (a) the entry points exist: an empty or folded-away object must not pass ---------------------------------
execute_process(COMMAND "${NM}" --defined-only "${OBJECT}" RESULT_VARIABLE rc OUTPUT_VARIABLE defined)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME}: ${NM} failed on ${OBJECT}")
endif()
set(missing "")
foreach(sym IN LISTS REQUIRED)
  if(NOT defined MATCHES "(^|\n)[0-9a-fA-F]+ T ${sym}(\n|$)")
    list(APPEND missing ${sym})
  endif()
endforeach()
if(missing)
  list(JOIN missing " " missing)
  message(FATAL_ERROR "${NAME}: entry points not defined in ${OBJECT}: ${missing}")
endif()

# --- (b) every undefined symbol is an allowlisted integer helper ----------------------------------------------
# Violations are collected here and reported after (c), so a failing configuration still shows helpers and size.
execute_process(COMMAND "${NM}" --undefined-only "${OBJECT}" RESULT_VARIABLE rc OUTPUT_VARIABLE undefined)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NAME}: ${NM} failed on ${OBJECT}")
endif()
string(REGEX MATCHALL "U [^\n]+" undefined "${undefined}")
set(helpers "")
set(block_routines "")
set(failures "")
set(rejected "")
foreach(entry IN LISTS undefined)
  string(SUBSTRING "${entry}" 2 -1 sym)
  if(sym IN_LIST allowed_helpers)
    list(APPEND helpers ${sym})
  elseif(sym IN_LIST compiler_block_routines)
    list(APPEND block_routines ${sym})
  else()
    classify("${sym}" kind)
    set(shown "${sym}")
    if(CXXFILT AND sym MATCHES "^_Z")
      execute_process(COMMAND "${CXXFILT}" "${sym}" OUTPUT_VARIABLE plain OUTPUT_STRIP_TRAILING_WHITESPACE)
      set(shown "${sym} \"${plain}\"")
    endif()
    list(APPEND failures "${NAME}: FAIL: undefined symbol ${shown} (${kind})")
    list(APPEND rejected ${sym})
  endif()
endforeach()

# --- (c) report: the helpers this configuration pulls in, and the object's size -------------------------------
if(helpers)
  list(SORT helpers)
  list(JOIN helpers " " helper_text)
else()
  set(helper_text "(none)")
endif()
# Also kept for the end of the test command (.ci/test prints $GLINT_REPORT_DIR/*.txt).
function(keep line)
  message("${line}")
  if(DEFINED ENV{GLINT_REPORT_DIR})
    file(APPEND "$ENV{GLINT_REPORT_DIR}/cross.${NAME}.txt" "${line}\n")
  endif()
endfunction()
keep("${NAME}: libgcc helpers: ${helper_text}")
if(block_routines)
  list(SORT block_routines)
  list(JOIN block_routines " " block_text)
  keep("${NAME}: compiler-emitted block routines (GCC's freestanding contract): ${block_text}")
endif()

# Berkeley "text" counts code and read-only data together; the per-section listing separates them.
execute_process(COMMAND "${SIZE}" -A "${OBJECT}" OUTPUT_VARIABLE sections)
set(code 0)
set(rodata 0)
string(REGEX MATCHALL "\n\\.(text|rodata)[^ \t\n]*[ \t]+[0-9]+" rows "${sections}")
foreach(row IN LISTS rows)
  string(REGEX MATCH "[0-9]+$" bytes "${row}")
  if(row MATCHES "^\n\\.text")
    math(EXPR code "${code} + ${bytes}")
  else()
    math(EXPR rodata "${rodata} + ${bytes}")
  endif()
endforeach()
execute_process(COMMAND "${SIZE}" "${OBJECT}" OUTPUT_VARIABLE berkeley)
string(REGEX MATCH "\n[ \t]*([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" _ "${berkeley}")
keep("${NAME}: size: text ${CMAKE_MATCH_1} B (code .text* ${code} B + read-only data .rodata* ${rodata} B), data ${CMAKE_MATCH_2} B, bss ${CMAKE_MATCH_3} B")

if(failures)
  foreach(line sym IN ZIP_LISTS failures rejected)
    message("${line}")
    if(OBJDUMP)
      report_callers(${sym})
    endif()
  endforeach()
  list(LENGTH failures n)
  message(FATAL_ERROR "${NAME}: ${n} undefined symbol(s) outside the integer-helper allowlist (listed above)")
endif()
message("${NAME}: OK")
