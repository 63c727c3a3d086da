# The tools' support library: everything the CLI's subcommands, the micro-benchmarks and the tools' tests share
# (option parsing, materials and scene options in cli/, timing and records in bench/, input families and
# float32 drift in stability/), linked by each of them, never compiled twice by path. Found by glob: a new
# helper file touches no shared file; only main.cpp and the cmd_<name>.cpp subcommands make the CLI itself.
file(GLOB SPANSHADE_TOOL_SUPPORT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/stability/*.cpp)
list(FILTER SPANSHADE_TOOL_SUPPORT_SOURCES EXCLUDE REGEX "/cli/(main|cmd_[^/]*)\\.cpp$")
add_library(spanshade_tool_support STATIC ${SPANSHADE_TOOL_SUPPORT_SOURCES})
target_include_directories(spanshade_tool_support PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR}/bench ${CMAKE_CURRENT_SOURCE_DIR}/stability)
target_link_libraries(spanshade_tool_support
  PUBLIC spanshade spanshade_reference $<TARGET_NAME_IF_EXISTS:spanshade_raster>
  PRIVATE spanshade_internal spanshade_warnings)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/build_info.cmake)
spanshade_bench_build_info(spanshade_tool_support)

# The `spanshade` CLI: main.cpp plus one cmd_<name>.cpp per subcommand, found by glob so that adding a
# subcommand touches no shared file.
file(GLOB SPANSHADE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_*.cpp)
add_executable(spanshade_cli ${SPANSHADE_CLI_SOURCES})
set_target_properties(spanshade_cli PROPERTIES OUTPUT_NAME spanshade)
target_link_libraries(spanshade_cli PRIVATE spanshade_tool_support spanshade_warnings)
spanshade_bench_build_info(spanshade_cli)
add_subdirectory(example)  # tools/example: the minimal embedding example (spanshade_example)
add_subdirectory(llvmpipe)  # tools/llvmpipe: the report's llvmpipe comparison (only with EGL + GL found)
add_subdirectory(crossarch)  # tools/crossarch: the x86 / AArch64 output comparison (spanshade_crossarch)
