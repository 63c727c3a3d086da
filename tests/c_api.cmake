# The C API test: tests/c/test_c_api.c is compiled as strict C99 (the header must be plain C), the
# C++ reference side in its own file; the two outputs are compared bit for bit.
add_executable(spanshade_c_api_test ${CMAKE_CURRENT_SOURCE_DIR}/c/test_c_api.c ${CMAKE_CURRENT_SOURCE_DIR}/c/cxx_side.cpp)
set_target_properties(spanshade_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/c/test_c_api.c PROPERTIES COMPILE_OPTIONS "-Wpedantic")
target_link_libraries(spanshade_c_api_test PRIVATE spanshade spanshade_warnings)
add_test(NAME c_api COMMAND spanshade_c_api_test)
