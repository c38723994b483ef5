# no_softfloat_step.cmake - fails if the fixed-point step path can reach a floating-point
# routine on Cortex-M0 (no FPU: every float or double operation is a call to a soft-float
# helper of libgcc, or to libm).
# Run by CTest: cmake -DOBJDUMP=... -DEMULATOR="qemu-run.sh;machine" -DELF=... -P this file.
#
# What it checks, on the linked program ELF (hk_bm_step_roots.c, cortex-m0 fixed build):
# 1. Roots: the program runs under the emulator and prints the step path's entry points: the
#    kernel's stepping calls (hk_sys_step, _step1, _step2, _update_outputs, _reset, _save,
#    _restore, hk_int_step, hk_int_invalidate), the port's SysTick_Handler, the composed servo4
#    step, and the functions the kernel calls through pointers while stepping, as each built-in
#    plant configures them (ode.f, ode.jac, every model's outputs, derivs, partials, update,
#    project).
# 2. Call graph: objdump -d of the whole ELF; an edge for every bl and every branch to the
#    start of another function (tail calls). Every function reachable from the roots is walked,
#    libc included.
# 3. Verdict: no reachable call may go to a soft-float helper (__aeabi_d*, __aeabi_f*,
#    __aeabi_cd*, __aeabi_cf*, __aeabi_[u]i2d/f, __aeabi_[u]l2d/f, the generic libgcc
#    __adddf3 ... __powisf2 family) or to a libm function. Calls through pointers inside the
#    walked code (blx rN) are counted and reported; their targets are the roots of step 1.
# 4. Self-test: the same walk from hk_int_init, which computes h * coefficient in double at
#    configuration time, must find a helper; otherwise the check would be blind.
cmake_minimum_required(VERSION 3.20)
if(NOT OBJDUMP OR NOT ELF OR NOT EMULATOR)
  message(FATAL_ERROR "usage: cmake -DOBJDUMP=... -DEMULATOR=... -DELF=... -P no_softfloat_step.cmake")
endif()

set(FLOAT_HELPER "^(__aeabi_(d|f|cd|cf|u?i2[df]|u?l2[df])[a-z0-9]*|__(add|sub|mul|div|neg)[sdtx]f3|__float(un)?[sdt]i[sdtx]f|__fix(uns)?[sdtx]f[sdt]i|__(extend|trunc)[sdtx]f[sdtx]f2|__(eq|ne|gt|ge|lt|le|unord|cmp)[sdtx]f2|__powi[sdtx]f2|__ieee754_[a-z0-9]+|__kernel_[a-z]+|(a?sinh?|a?cosh?|a?tanh?|atan2|sqrt|cbrt|exp2?|expm1|log|log2|log10|log1p|pow|hypot|floor|ceil|round|lround|trunc|fmod|remainder|fabs|fmin|fmax|fma|ldexp|frexp|modf|scalbn)[fl]?)$")

# ---- 1. the roots, from the program itself ----
execute_process(COMMAND ${EMULATOR} ${ELF} OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${ELF} failed under the emulator (status ${rc}):\n${out}${err}")
endif()
string(REGEX MATCHALL "hk_step_root 0x[0-9a-f]+ [^\n]*" root_lines "${out}")
set(roots "")
foreach(l IN LISTS root_lines)
  string(REGEX MATCH "^hk_step_root 0x([0-9a-f]+) (.*)$" _ "${l}")
  set(what "${CMAKE_MATCH_2}")
  math(EXPR a "0x${CMAKE_MATCH_1} & ~1" OUTPUT_FORMAT HEXADECIMAL) # clear the Thumb bit
  string(TOLOWER "${a}" a)
  string(REGEX REPLACE "^0x0*" "" a "${a}")
  list(APPEND roots ${a})
  set(what_${a} "${what}")
endforeach()
list(REMOVE_DUPLICATES roots)
list(LENGTH roots nroots)
if(nroots LESS 10)
  message(FATAL_ERROR "only ${nroots} step roots printed:\n${out}")
endif()

# ---- 2. the call graph ----
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${ELF} OUTPUT_VARIABLE dis RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${ELF}")
endif()
string(REPLACE ";" "," dis "${dis}")
string(REPLACE "[" "(" dis "${dis}") # brackets would group list elements
string(REPLACE "]" ")" dis "${dis}")
string(REPLACE "\n" ";" lines "${dis}")
set(cur "")
foreach(l IN LISTS lines)
  if(l MATCHES "^([0-9a-f]+) <([^>]+)>:$")
    set(fname "${CMAKE_MATCH_2}")
    string(REGEX REPLACE "^0+" "" cur "${CMAKE_MATCH_1}")
    set(name_${cur} "${fname}")
    set(addr_of_${fname} ${cur})
  elseif(cur AND l MATCHES "\tb[a-z.]*\t([0-9a-f]+) <([^>+]+)>$")
    list(APPEND calls_${cur} ${CMAKE_MATCH_1})
  elseif(cur AND l MATCHES "\tblx\tr[0-9]+")
    math(EXPR indirect_${cur} "${indirect_${cur}} + 1")
  endif()
endforeach()

# walk from the roots; out_bad gets "path -> helper" lines, out_n the functions reached
function(walk start out_bad out_n out_ind)
  set(queue ${start})
  set(bad "")
  set(reached "")
  set(n 0)
  set(ind 0)
  foreach(a ${start})
    set(path_${a} "${name_${a}}")
    if(DEFINED what_${a})
      set(path_${a} "${name_${a}} (${what_${a}})")
    endif()
    set(seen_${a} 1)
  endforeach()
  while(queue)
    list(POP_FRONT queue a)
    list(APPEND reached ${a})
    math(EXPR n "${n} + 1")
    if(indirect_${a})
      math(EXPR ind "${ind} + ${indirect_${a}}")
    endif()
    foreach(c IN LISTS calls_${a})
      set(cn "${name_${c}}")
      if(cn MATCHES "${FLOAT_HELPER}")
        list(APPEND bad "${path_${a}} -> ${cn}")
      elseif(NOT seen_${c})
        set(seen_${c} 1)
        list(APPEND queue ${c})
        set(path_${c} "${path_${a}} -> ${cn}")
      endif()
    endforeach()
  endwhile()
  list(REMOVE_DUPLICATES bad)
  set(${out_bad} "${bad}" PARENT_SCOPE)
  set(${out_n} ${n} PARENT_SCOPE)
  set(names "")
  foreach(a IN LISTS reached)
    list(APPEND names "${name_${a}}")
  endforeach()
  list(REMOVE_DUPLICATES names)
  list(SORT names)
  string(REPLACE ";" " " names "${names}")
  set(${out_n}_names "${names}" PARENT_SCOPE)
  set(${out_ind} ${ind} PARENT_SCOPE)
endfunction()

foreach(a IN LISTS roots)
  if(NOT DEFINED name_${a})
    message(FATAL_ERROR "root 0x${a} (${what_${a}}) is no function in the disassembly")
  endif()
endforeach()

# ---- 4. self-test first: a configuration function that does use double ----
if(NOT DEFINED addr_of_hk_int_init)
  message(FATAL_ERROR "hk_int_init not found in ${ELF}")
endif()
walk("${addr_of_hk_int_init}" probe probe_n probe_ind)
if(NOT probe)
  message(FATAL_ERROR "self-test: no soft-float call found from hk_int_init: the check is blind")
endif()
list(LENGTH probe nprobe)
list(GET probe 0 first)
message(STATUS "self-test: hk_int_init reaches ${nprobe} soft-float call sites, e.g. ${first}")

# ---- 3. the step path ----
walk("${roots}" bad n ind)
set(rlist "")
foreach(a IN LISTS roots)
  string(APPEND rlist "\n  0x${a} ${name_${a}} (${what_${a}})")
endforeach()
message(STATUS "${nroots} roots:${rlist}")
message(STATUS "${n} functions reachable from them (${n_names}); ${ind} calls through pointers inside them")
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "the fixed-point step path calls floating-point routines:\n  ${bad}")
endif()
message(STATUS "no soft-float helper or libm function on the fixed-point step path")
