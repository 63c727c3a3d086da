# The rasterizer around the kernel: mesh loading (assimp), procedural meshes, camera, scanline spans with a
# depth buffer, span capture, PNG output and error maps. It calls the kernel only through its public API,
# exactly as an embedding rasterizer would; it is not part of the installed library.
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

add_library(spanshade_raster STATIC
  mesh.cpp
  import_isolated.cpp
  mesh_build.cpp
  mesh_precheck.cpp
  procedural.cpp
  mesh_set.cpp
  camera.cpp
  triangle_setup.cpp
  depth_pass.cpp
  worker_pool.cpp
  frame_context.cpp
  rasterizer.cpp
  shade_frame.cpp
  span_capture.cpp
  png_io.cpp
  error_map.cpp
  staged_output.cpp)
target_include_directories(spanshade_raster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(spanshade_raster
  PUBLIC spanshade spanshade_reference glm::glm
  PRIVATE assimp::assimp PNG::PNG Threads::Threads spanshade_warnings)
# The depth pass must decide alike on every ISA (depth_pass.hpp): no multiply-add contraction.
target_compile_options(spanshade_raster PRIVATE -ffp-contract=off)
