# Fails unless an object compiled for another target (the mlp plugin's AVX2
# copy, plugins/mlp/batch_passes_avx2.cpp) defines only code that no other
# object can define: each external function must carry one of the copy's
# own names. A shared inline function or template instantiation (std::min,
# say) would be merged with the baseline's by the linker, which may keep
# the AVX2 code for every caller. Data (UBSan's typeinfo of function types,
# say) holds no instructions and may be shared.
# Code that runs when the plugin is loaded, on any CPU, must not be there
# either: C++ static initialisers (_GLOBAL__sub_I_...) fail it too.
#   cmake -DNM=nm -DOBJECTS="a.o|b.o" -DPICK=batch_passes_avx2
#         -DOWN="ebnn_mlp_avx2_Eigen|_ZN4ebnn3mlp5batch4avx2" -P CheckTargetCopy.cmake
string(REPLACE "|" ";" objects "${OBJECTS}")
list(FILTER objects INCLUDE REGEX "${PICK}")
list(LENGTH objects found)
if(NOT found EQUAL 1)
  message(FATAL_ERROR "expected one object matching '${PICK}', found ${found}")
endif()
execute_process(COMMAND "${NM}" --defined-only "${objects}" OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${objects}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(checked 0)
set(foreign "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F]* +[TWi] +(.+)$")  # code others see: text, weak (upper case: external), indirect
    set(symbol "${CMAKE_MATCH_1}")
    math(EXPR checked "${checked} + 1")
    if(NOT symbol MATCHES "${OWN}")
      list(APPEND foreign "${symbol}")
    endif()
  endif()
endforeach()
if(foreign)
  list(JOIN foreign "\n  " shown)
  message(FATAL_ERROR "${objects} defines code another object may define too:\n  ${shown}")
endif()
if(listing MATCHES "_GLOBAL__(sub_)?I_")
  message(FATAL_ERROR "${objects} has static initialisers, which run at load time on any CPU")
endif()
if(checked EQUAL 0)
  message(FATAL_ERROR "${NM} listed no external code in ${objects}")
endif()
message(STATUS "${checked} external functions, all the copy's own")
