# A minimal embedding example: a scanline rasterizer shading one triangle span by span (build/bin/spanshade_example).
add_executable(spanshade_example scanline_example.cpp)
target_link_libraries(spanshade_example PRIVATE spanshade spanshade_warnings)

# The per-span hook example: a host's static drawSpan(), a depth test, one SpanQueue per OpenMP thread
# (build/bin/spanshade_span_hook_example). Without OpenMP it runs single-threaded, same image.
find_package(OpenMP COMPONENTS CXX)
add_executable(spanshade_span_hook_example span_hook_example.cpp)
target_link_libraries(spanshade_span_hook_example PRIVATE spanshade spanshade_warnings
  $<TARGET_NAME_IF_EXISTS:OpenMP::OpenMP_CXX>)
