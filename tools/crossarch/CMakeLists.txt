# spanshade_crossarch: writes a fixed span set's outputs on one architecture and compares two such files
# (scripts/cross-aarch64.sh runs it on x86 and under qemu-aarch64). Its inputs must be the same floats on every
# architecture, so no FMA contraction here either (gcc contracts by default on AArch64 in GNU modes).
add_executable(spanshade_crossarch crossarch.cpp)
target_compile_options(spanshade_crossarch PRIVATE -ffp-contract=off)
target_link_libraries(spanshade_crossarch PRIVATE spanshade spanshade_warnings)
# No PIE: `probe` runs are traced under qemu with -dfilter on this binary's .text, at fixed addresses.
target_link_options(spanshade_crossarch PRIVATE -no-pie)
