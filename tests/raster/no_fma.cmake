# Fails when the disassembly of any of FILES (a ;-list) contains a fused
# multiply-add: the back end's bit identity across targets (raster/isa.h)
# rests on every target rounding each multiply and each add separately.
# Run as: cmake -DOBJDUMP=... -DFILES=a;b -P no_fma.cmake
foreach(file IN LISTS FILES)
  execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${file}
                  OUTPUT_VARIABLE disassembly RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "objdump failed on ${file}")
  endif()
  string(REGEX MATCHALL "[ \t]vfn?m(add|sub|addsub|subadd)[0-9]+[ps][sd][^\n]*" found "${disassembly}")
  list(LENGTH found count)
  if(count GREATER 0)
    list(GET found 0 first)
    message(FATAL_ERROR "${file}: ${count} fused multiply-add instruction(s), e.g. '${first}'")
  endif()
  string(LENGTH "${disassembly}" size)
  message(STATUS "${file}: no FMA in ${size} bytes of disassembly")
endforeach()
