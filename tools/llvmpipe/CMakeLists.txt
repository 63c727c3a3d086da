# spanshade_llvmpipe: the same scene rendered by Mesa's llvmpipe (EGL surfaceless, OpenGL 4.5 core), for the
# report's whole-frame comparison. Built only where Debian's EGL and GL development files are found
# (libegl-dev, libgl-dev); without them the report says the comparison was skipped.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND AND TARGET spanshade_raster)
  add_executable(spanshade_llvmpipe llvmpipe_frame.cpp)
  target_link_libraries(spanshade_llvmpipe PRIVATE spanshade_tool_support spanshade_raster OpenGL::OpenGL OpenGL::EGL spanshade_warnings)
  message(STATUS "spanshade_llvmpipe: EGL and OpenGL found, the llvmpipe comparison tool is built")
else()
  message(STATUS "spanshade_llvmpipe: EGL or OpenGL development files not found (libegl-dev, libgl-dev), not built")
endif()
