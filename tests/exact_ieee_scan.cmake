# exact-ieee's machine code holds no fused multiply-add and no rsqrt/rcp estimate, for every ISA of this build,
# x86-64 and AArch64 alike (tools/crossarch/exact_ieee_scan.py; in a cross build CMAKE_OBJDUMP is the target's).
# Optimized, uninstrumented builds only: that is the code a user ships; at -O0 the kernel's arithmetic sits in
# out-of-line helpers the scan does not attribute to it, and a sanitized binary took over 120 s to disassemble.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _scan_build_type)
if(SPANSHADE_PYTHON3 AND CMAKE_OBJDUMP AND TARGET spanshade_crossarch
   AND _scan_build_type MATCHES "^(RELEASE|RELWITHDEBINFO|MINSIZEREL)$" AND NOT SPANSHADE_SANITIZE AND NOT SPANSHADE_TSAN)
  set(_scan_isas "")
  foreach(isa IN ITEMS scalar ${SPANSHADE_ISAS})
    list(APPEND _scan_isas --isa ${isa})
  endforeach()
  add_test(NAME exact_ieee_no_fma
           COMMAND ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/crossarch/exact_ieee_scan.py
                   --objdump ${CMAKE_OBJDUMP} --binary $<TARGET_FILE:spanshade_crossarch> ${_scan_isas})
  set_tests_properties(exact_ieee_no_fma PROPERTIES TIMEOUT 120)
endif()
