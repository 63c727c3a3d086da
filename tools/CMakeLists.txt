# The `spanshade` CLI: main.cpp plus one cmd_<name>.cpp per subcommand, found by glob so that adding a
# subcommand touches no shared file. Shared CLI helpers live in cli/common.*.
file(GLOB SPANSHADE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(spanshade_cli ${SPANSHADE_CLI_SOURCES})
set_target_properties(spanshade_cli PROPERTIES OUTPUT_NAME spanshade)
target_include_directories(spanshade_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(spanshade_cli PRIVATE spanshade spanshade_reference spanshade_warnings)
