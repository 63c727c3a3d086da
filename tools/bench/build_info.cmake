# spanshade_bench_build_info(<target>): tells tools/bench/bench_support.cpp how the library was built
# (build type, compile flags, the kernel's own and per-ISA options) and where the sources are (for the
# commit), so benchmark output records it without anyone typing it in.
function(spanshade_bench_build_info target)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" _cfg)
  get_target_property(_kernel_opts spanshade COMPILE_OPTIONS)
  string(REPLACE ";" " " _kernel_opts "${_kernel_opts}")
  # " | " separates the parts: a ";" would split the definition into a CMake list.
  set(_flags "${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_cfg}} | kernel: ${_kernel_opts}")
  foreach(isa sse41 avx2 avx512)
    get_source_file_property(_isa_opts ${PROJECT_SOURCE_DIR}/kernel/src/isa_${isa}.cpp
                             DIRECTORY ${PROJECT_SOURCE_DIR}/kernel COMPILE_OPTIONS)
    if(_isa_opts)
      string(REPLACE ";" " " _isa_opts "${_isa_opts}")
      string(APPEND _flags " | isa_${isa}.cpp: ${_isa_opts}")
    endif()
  endforeach()
  string(REGEX REPLACE "  +" " " _flags "${_flags}")
  target_compile_definitions(${target} PRIVATE
    SPANSHADE_BUILD_FLAGS="${_flags}" SPANSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPANSHADE_EXTRA_MESH_DIR="${SPANSHADE_EXTRA_MESH_DIR}")
endfunction()
