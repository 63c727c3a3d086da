# The `spanshade` CLI: main.cpp plus one cmd_<name>.cpp per subcommand, found by glob so that adding a
# subcommand touches no shared file. Shared CLI helpers live in cli/common.*.
file(GLOB SPANSHADE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(spanshade_cli ${SPANSHADE_CLI_SOURCES})
set_target_properties(spanshade_cli PROPERTIES OUTPUT_NAME spanshade)
target_include_directories(spanshade_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(spanshade_cli PRIVATE spanshade spanshade_reference spanshade_warnings)

# `spanshade bench` (cli/cmd_bench.cpp) runs on tools/bench/: timing, error statistics, JSON records.
file(GLOB SPANSHADE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
target_sources(spanshade_cli PRIVATE ${SPANSHADE_BENCH_SOURCES})
target_include_directories(spanshade_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(spanshade_cli PRIVATE $<TARGET_NAME_IF_EXISTS:spanshade_raster>)
# `spanshade stability` (cli/cmd_stability.cpp) runs on tools/stability/: input families, float32 drift.
file(GLOB SPANSHADE_STABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*.cpp)
target_sources(spanshade_cli PRIVATE ${SPANSHADE_STABILITY_SOURCES})
target_include_directories(spanshade_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/stability)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/build_info.cmake)
spanshade_bench_build_info(spanshade_cli)
add_subdirectory(example)  # tools/example: the minimal embedding example (spanshade_example)
add_subdirectory(llvmpipe)  # tools/llvmpipe: the report's llvmpipe comparison (only with EGL + GL found)
add_subdirectory(crossarch)  # tools/crossarch: the x86 / AArch64 output comparison (spanshade_crossarch)
