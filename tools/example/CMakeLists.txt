# A minimal embedding example: a scanline rasterizer shading one triangle span by span (build/bin/spanshade_example).
add_executable(spanshade_example scanline_example.cpp)
target_link_libraries(spanshade_example PRIVATE spanshade spanshade_warnings)
