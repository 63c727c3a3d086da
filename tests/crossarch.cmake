# The cross-ISA output contract on this machine's ISAs: spanshade_crossarch's span set written once and compared
# with itself, every ISA against every other (exact-ieee the same bytes, every other method 1 LSB, adaptive at
# tolerance 2 within 2 tolerance + 1 LSB). CI's AArch64 job compares the same file across architectures; this catches an x86
# ISA leaving the contract before that. Release builds only (under ASan it is slow, and a cross build runs the
# AArch64 side in that job).
if(TARGET spanshade_crossarch AND NOT SPANSHADE_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  set(_crossarch_file ${CMAKE_CURRENT_BINARY_DIR}/crossarch_this_machine.bin)
  add_test(NAME crossarch_write COMMAND spanshade_crossarch write ${_crossarch_file})
  set_tests_properties(crossarch_write PROPERTIES FIXTURES_SETUP crossarch_file)
  add_test(NAME crossarch_isas_agree COMMAND spanshade_crossarch compare ${_crossarch_file} ${_crossarch_file})
  set_tests_properties(crossarch_isas_agree PROPERTIES FIXTURES_REQUIRED crossarch_file)
  add_dependencies(spanshade_tests spanshade_crossarch)
endif()
