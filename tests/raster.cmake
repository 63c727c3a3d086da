# Rasterizer and render tests (test_mesh_*.cpp, test_raster_*.cpp): they use the CLI's material setups
# (tools/cli/common.cpp, which registers no command) and run the CLI binary itself for the bad-input cases.
if(TARGET spanshade_raster AND TARGET spanshade_cli)
  target_sources(spanshade_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli/common.cpp)
  target_include_directories(spanshade_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
  add_dependencies(spanshade_tests spanshade_cli)
endif()
