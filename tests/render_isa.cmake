# The cross-ISA contract (spanshade.h) on rendered images: `spanshade render --isa I` for every ISA the CPU
# supports, default mesh and meshes/teapot.obj, both materials, every method, 128x128: exact-ieee PNGs
# byte-identical, every other method within 1 per channel (tests/render_isa_check.py; PNGs via python3-pil).
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# A scalar-only build (SPANSHADE_ISAS empty) has nothing to compare across.
if(SPANSHADE_PYTHON3 AND TARGET spanshade_cli AND TARGET spanshade_raster AND SPANSHADE_ISAS)
  add_test(NAME render_isa_identical
    COMMAND ${SPANSHADE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/render_isa_check.py
      --cli $<TARGET_FILE:spanshade_cli> --outdir ${CMAKE_CURRENT_BINARY_DIR}/render_isa --size 128x128
      --mesh default --mesh ${PROJECT_SOURCE_DIR}/meshes/teapot.obj --runner "${SPANSHADE_TEST_RUNNER}")
  set_tests_properties(render_isa_identical PROPERTIES TIMEOUT 300)
endif()
