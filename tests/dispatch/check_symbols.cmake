# The check of kernel/dispatch.hpp: no lane template of a SIMD target may be
# left out of line in the code outside that target's own namespace, where it
# would be compiled as baseline code calling the target's lane operations
# (slow, and across mismatched vector calling conventions). Every defined
# function whose name mentions a Highway target namespace (N_AVX3, N_AVX2,
# N_SCALAR, ...) must itself live in a per-target scope: dtraj::N_*,
# dtraj::bench::N_*, hwy::N_*, or a per-target batch path XLanes<hwy::N_*>.
#
# cmake -DNM=nm -DOBJECTS="a.o|b.o" -P check_symbols.cmake
if(NOT NM OR NOT OBJECTS)
  message(FATAL_ERROR "usage: cmake -DNM=... -DOBJECTS=... -P check_symbols.cmake")
endif()
string(REPLACE "|" ";" OBJECTS "${OBJECTS}")
set(bad "")
set(checked 0)
foreach(obj IN LISTS OBJECTS)
  execute_process(COMMAND ${NM} -C --defined-only ${obj} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${obj}")
  endif()
  string(REPLACE "\n" ";" lines "${out}")
  foreach(line IN LISTS lines)
    # address, type (code: T t W w), name
    if(NOT line MATCHES "^[0-9a-f]+ [TtWw] (.*)$")
      continue()
    endif()
    set(name "${CMAKE_MATCH_1}")
    if(NOT name MATCHES "::N_[A-Z][A-Z0-9_]*::")
      continue()
    endif()
    math(EXPR checked "${checked} + 1")
    # the scope of the function's own name: operators' brackets, template
    # arguments, the parameters and a return type taken out
    string(REPLACE "(anonymous namespace)" "anon" scope "${name}")
    string(REGEX REPLACE "operator(<<|>>|<=|>=|<|>)" "operator_" scope "${scope}")
    set(prev "")
    while(NOT scope STREQUAL prev)
      set(prev "${scope}")
      string(REGEX REPLACE "<[^<>]*>" "" scope "${scope}")
    endwhile()
    string(REGEX REPLACE "\\(.*$" "" scope "${scope}")
    string(STRIP "${scope}" scope)
    string(REGEX REPLACE "^.* " "" scope "${scope}")
    if(scope MATCHES "^(dtraj::N_|dtraj::bench::N_|hwy::N_|dtraj::[A-Za-z]+Lanes::)")
      continue()
    endif()
    string(APPEND bad "\n  ${obj}: ${name}")
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "lane templates out of line outside their target's code (kernel/dispatch.hpp):${bad}")
endif()
message(STATUS "${checked} per-target functions, all in their target's scope")
