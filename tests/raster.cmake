# Rasterizer and render tests (test_mesh_*.cpp, test_raster_*.cpp): they use the CLI's material setups
# and scene options (tools/cli/common.cpp, scene_options.cpp, which register no command) and run the CLI
# binary itself for the bad-input cases.
if(TARGET spanshade_raster AND TARGET spanshade_cli)
  target_sources(spanshade_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli/common.cpp
                                         ${PROJECT_SOURCE_DIR}/tools/cli/scene_options.cpp)
  target_include_directories(spanshade_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
  add_dependencies(spanshade_tests spanshade_cli)
endif()
