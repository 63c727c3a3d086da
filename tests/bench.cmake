# `spanshade bench` end to end on a small procedural mesh (one round, a few seconds): its JSON must be
# complete (tools/report/check_bench_json.py). No timing is looked at.
find_program(SPANSHADE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SPANSHADE_PYTHON3 AND TARGET spanshade_cli AND TARGET spanshade_raster)
  add_test(NAME bench_cli_json
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" bench --quick --mesh procedural:icosphere-320 --rounds 1 --frame-rounds 1 --json \"$1\" >/dev/null && \"$2\" \"$3\" --bench \"$1\""
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json
      ${SPANSHADE_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/report/check_bench_json.py)
  set_tests_properties(bench_cli_json PROPERTIES TIMEOUT 300)
  # --size replaces the frame sizes (the report's high-resolution run uses it).
  add_test(NAME bench_cli_size
    COMMAND sh -c "${SPANSHADE_TEST_RUNNER} \"$0\" bench --quick --size 96 --isa scalar --mesh procedural:icosphere-320 --rounds 1 --frame-rounds 1 --json \"$1\" >/dev/null && grep -q '\"width\": 96' \"$1\""
      $<TARGET_FILE:spanshade_cli> ${CMAKE_CURRENT_BINARY_DIR}/bench_size.json)
  add_test(NAME bench_cli_bad_size COMMAND spanshade_cli bench --size 8)  # a target name: a cross build runs it emulated
  set_tests_properties(bench_cli_bad_size PROPERTIES WILL_FAIL TRUE)
endif()
