# The include graph runs only downward (kernel <- raster <- tools <- bench, tests/<library> like its library,
# no file including another library's private sources): scripts/check_include_graph.py over the source tree.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SPANSHADE_PYTHON3)
  add_test(NAME include_graph
           COMMAND ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_include_graph.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(include_graph PROPERTIES TIMEOUT 60)
endif()
