# float64 references (standard Phong, slerp) for tests, benchmarks and tools; not installed.
add_library(spanshade_reference STATIC reference.cpp)
target_include_directories(spanshade_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spanshade_reference PUBLIC spanshade glm::glm PRIVATE spanshade_warnings)
